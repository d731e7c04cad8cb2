// YamlEditor: byte-range edits of a YAML text from yaml-cpp's marks (see yaml_edit.hpp).
#include "config/yaml_edit.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "io/number_text.hpp"

namespace pb::config {

std::string path_text(const YamlPath& path) {
  std::string s;
  for (const auto& item : path) {
    if (const auto* key = std::get_if<std::string>(&item)) {
      if (!s.empty()) s += '.';
      s += *key;
    } else {
      s += "[" + std::to_string(std::get<std::size_t>(item)) + "]";
    }
  }
  return s.empty() ? "(document)" : s;
}

namespace {

struct Failure {
  std::string why;
};

bool is_space(char c) { return c == ' ' || c == '\t'; }

}  // namespace

// The text-side knowledge: where a node ends, where a key's colon is.
struct YamlEditor::Impl {
  const std::string& text;
  std::size_t bom;

  std::size_t start(const YAML::Node& n) const { return static_cast<std::size_t>(n.Mark().pos) + bom; }
  char at(std::size_t i) const { return i < text.size() ? text[i] : '\0'; }

  // The end of a quoted scalar that starts at `i` (one past the closing quote).
  std::size_t quoted_end(std::size_t i) const {
    const char q = text[i];
    for (std::size_t j = i + 1; j < text.size(); ++j) {
      if (q == '"' && text[j] == '\\') {
        ++j;
      } else if (text[j] == q) {
        if (q == '\'' && at(j + 1) == '\'') {
          ++j;
          continue;
        }
        return j + 1;
      }
    }
    throw Failure{"a quoted string is not closed"};
  }

  // One past the bracket that closes the flow collection opening at `i`.
  std::size_t flow_end(std::size_t i) const {
    int depth = 0;
    for (std::size_t j = i; j < text.size(); ++j) {
      const char c = text[j];
      if (c == '"' || c == '\'') {
        j = quoted_end(j) - 1;
      } else if (c == '#' && j > 0 && (is_space(text[j - 1]) || text[j - 1] == '\n')) {
        while (j < text.size() && text[j] != '\n') ++j;
      } else if (c == '[' || c == '{') {
        ++depth;
      } else if (c == ']' || c == '}') {
        if (--depth == 0) return j + 1;
      }
    }
    throw Failure{"a flow collection is not closed"};
  }

  std::size_t plain_end(std::size_t i, bool in_flow) const {
    std::size_t j = i;
    while (j < text.size()) {
      const char c = text[j];
      if (c == '\n' || c == '\r') break;
      if (c == '#' && j > i && is_space(text[j - 1])) break;
      if (in_flow && (c == ',' || c == ']' || c == '}')) break;
      if (c == ':' && (is_space(at(j + 1)) || at(j + 1) == '\n' || (in_flow && at(j + 1) == ','))) break;
      ++j;
    }
    while (j > i && is_space(text[j - 1])) --j;
    return j;
  }

  std::size_t end(const YAML::Node& n, bool in_flow) const {
    const std::size_t s = start(n);
    const char c = at(s);
    if (c == '*' || c == '&' || c == '!')
      throw Failure{"an anchor, alias or tag at offset " + std::to_string(s) + " (edit that part by hand)"};
    if (n.IsMap() || n.IsSequence()) {
      if (n.Style() == YAML::EmitterStyle::Flow) {
        if (c != '[' && c != '{') throw Failure{"a flow collection does not start where the parser says"};
        return flow_end(s);
      }
      std::size_t e = s;
      if (n.IsMap()) {
        for (const auto& kv : n) {
          e = std::max(e, end(kv.first, false));
          if (!kv.second.IsNull()) e = std::max(e, end(kv.second, false));
        }
      } else {
        for (const auto& item : n) e = std::max(e, item.IsNull() ? s + 1 : end(item, false));
      }
      return e;
    }
    if (n.IsScalar()) {
      if (c == '|' || c == '>') throw Failure{"a block scalar (| or >) cannot be edited in place"};
      if (c == '"' || c == '\'') return quoted_end(s);
      const std::size_t e = plain_end(s, in_flow);
      if (std::string_view(text).substr(s, e - s) != n.Scalar())
        throw Failure{"a plain scalar over several lines cannot be edited in place"};
      return e;
    }
    throw Failure{"an empty value has no extent"};
  }

  // Just past the ':' that follows the key node.
  std::size_t after_colon(const YAML::Node& key, bool in_flow) const {
    std::size_t j = end(key, in_flow);
    while (is_space(at(j))) ++j;
    if (at(j) != ':') throw Failure{"no ':' after the key '" + key.Scalar() + "'"};
    return j + 1;
  }

  std::size_t line_end(std::size_t e) const {
    const auto nl = text.find('\n', e);
    return nl == std::string::npos ? text.size() : nl;
  }
};

YamlEditor::YamlEditor(std::string text) : text_(std::move(text)) {
  if (text_.rfind("\xEF\xBB\xBF", 0) == 0) bom_ = 3;
}

std::optional<YamlEditor> YamlEditor::parse(std::string text, std::string* error) {
  try {
    auto root = YAML::Load(text);
    if (!root.IsMap()) {
      if (error) *error = "the document is not a mapping";
      return std::nullopt;
    }
  } catch (const YAML::Exception& e) {
    if (error) *error = "YAML syntax: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")";
    return std::nullopt;
  }
  return YamlEditor(std::move(text));
}

namespace {

// The node at `path` (undefined if a key is missing); throws if an index is out of range or a
// step is not a collection.
std::optional<YAML::Node> walk(YAML::Node node, const YamlPath& path, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    if (const auto* key = std::get_if<std::string>(&path[i])) {
      if (!node.IsMap()) throw Failure{path_text(YamlPath(path.begin(), path.begin() + i)) + " is not a mapping"};
      // reset(), not =: a yaml-cpp Node's operator= writes into the node it refers to.
      std::optional<YAML::Node> next;
      for (auto kv : node)
        if (kv.first.IsScalar() && kv.first.Scalar() == *key) next.emplace(kv.second);
      if (!next) return std::nullopt;
      node.reset(*next);
    } else {
      const auto index = std::get<std::size_t>(path[i]);
      if (!node.IsSequence() || index >= node.size())
        throw Failure{path_text(YamlPath(path.begin(), path.begin() + i + 1)) + " does not exist"};
      const YAML::Node item = node[index];
      node.reset(item);
    }
  }
  return node;
}

bool flow_parent(const YAML::Node& n) { return n.Style() == YAML::EmitterStyle::Flow; }

}  // namespace

std::optional<std::string> YamlEditor::set(const YamlPath& path, const std::string& flow_value) {
  if (path.empty()) return "set: an empty path";
  Impl im{text_, bom_};
  try {
    const YAML::Node root = YAML::Load(text_);
    const auto found_parent = walk(root, path, path.size() - 1);
    if (!found_parent) return "set " + path_text(path) + ": " + path_text(YamlPath(path.begin(), path.end() - 1)) + " does not exist";
    const YAML::Node& parent = *found_parent;
    const bool in_flow = flow_parent(parent);
    Edit edit;
    if (const auto* key = std::get_if<std::string>(&path.back())) {
      if (!parent.IsMap()) return "set " + path_text(path) + ": the parent is not a mapping";
      std::optional<std::pair<YAML::Node, YAML::Node>> found;
      std::optional<YAML::Node> last_key, last_value;
      for (auto kv : parent) {
        if (kv.first.IsScalar() && kv.first.Scalar() == *key) found.emplace(kv.first, kv.second);
        last_key.emplace(kv.first);
        last_value.emplace(kv.second);
      }
      if (found) {
        const auto& value = found->second;
        if (value.IsNull()) {
          // `key:` with nothing, `key: ~` or `key: null`: the value goes right after the colon.
          const std::size_t colon = im.after_colon(found->first, in_flow);
          std::size_t j = colon;
          while (is_space(im.at(j))) ++j;
          std::size_t len = 0;
          for (std::string_view word : {"null", "Null", "NULL", "~"})
            if (std::string_view(text_).substr(j, word.size()) == word) len = word.size();
          edit = len ? Edit{j, len, flow_value} : Edit{colon, 0, " " + flow_value};
        } else {
          const auto s = im.start(value);
          edit = {s, im.end(value, in_flow) - s, flow_value};
        }
      } else if (in_flow) {
        const std::size_t close = im.end(parent, false) - 1;
        if (!last_key) {
          edit = {im.start(parent) + 1, 0, *key + ": " + flow_value};
        } else {
          std::size_t e = im.end(*last_key, true);
          if (!last_value->IsNull()) e = std::max(e, im.end(*last_value, true));
          if (e > close) return "set " + path_text(path) + ": cannot place the new key";
          edit = {e, 0, ", " + *key + ": " + flow_value};
        }
      } else {
        const std::size_t e = im.line_end(im.end(parent, false));
        const std::size_t column = parent.Mark().column;
        edit = {e, 0, "\n" + std::string(column, ' ') + *key + ": " + flow_value};
      }
    } else {
      const auto index = std::get<std::size_t>(path.back());
      if (!parent.IsSequence() || index >= parent.size()) return "set " + path_text(path) + ": no such item";
      const YAML::Node item = parent[index];
      if (item.IsNull()) return "set " + path_text(path) + ": an empty item cannot be edited in place";
      const auto s = im.start(item);
      edit = {s, im.end(item, in_flow) - s, flow_value};
    }
    // The same place set again (a second save of one key before result()): the later value wins.
    for (auto& e : edits_)
      if (e.pos == edit.pos && e.len == edit.len && (e.len > 0 || e.text.substr(0, e.text.find(':')) ==
                                                                       edit.text.substr(0, edit.text.find(':')))) {
        e.text = edit.text;
        return std::nullopt;
      }
    for (const auto& e : edits_)
      if (edit.pos < e.pos + e.len && e.pos < edit.pos + edit.len)
        return "set " + path_text(path) + ": overlaps another edit";
    edits_.push_back(std::move(edit));
  } catch (const Failure& f) {
    return "set " + path_text(path) + ": " + f.why;
  } catch (const YAML::Exception& e) {
    return "set " + path_text(path) + ": " + e.msg;
  }
  return std::nullopt;
}

std::optional<std::string> YamlEditor::append(const YamlPath& path,
                                              const std::vector<std::pair<std::string, std::string>>& entry) {
  if (entry.empty()) return "append: an empty entry";
  Impl im{text_, bom_};
  auto as_flow = [&] {
    std::string s = "{ ";
    for (std::size_t i = 0; i < entry.size(); ++i) s += (i ? ", " : "") + entry[i].first + ": " + entry[i].second;
    return s + " }";
  };
  try {
    const YAML::Node root = YAML::Load(text_);
    const auto found = walk(root, path, path.size());
    if (!found) {
      if (path.size() != 1 || !std::holds_alternative<std::string>(path[0]))
        return "append " + path_text(path) + ": it does not exist";
      // A new top-level block sequence at the end of the file.
      std::string s = (text_.empty() || text_.back() == '\n') ? "" : "\n";
      s += std::get<std::string>(path[0]) + ":\n";
      for (std::size_t i = 0; i < entry.size(); ++i)
        s += std::string(i ? "    " : "  - ") + entry[i].first + ": " + entry[i].second + "\n";
      edits_.push_back({text_.size(), 0, s});
      return std::nullopt;
    }
    const YAML::Node& seq = *found;
    if (seq.IsNull()) return set(path, "[" + as_flow() + "]");
    if (!seq.IsSequence()) return "append " + path_text(path) + ": it is not a list";
    if (flow_parent(seq)) {
      if (seq.size() == 0) {
        edits_.push_back({im.start(seq) + 1, 0, as_flow()});
      } else {
        edits_.push_back({im.end(seq[seq.size() - 1], true), 0, ", " + as_flow()});
      }
      return std::nullopt;
    }
    const std::size_t e = im.line_end(im.end(seq, false));
    const std::string indent(seq.Mark().column, ' ');
    std::string s;
    for (std::size_t i = 0; i < entry.size(); ++i)
      s += "\n" + indent + (i ? "  " : "- ") + entry[i].first + ": " + entry[i].second;
    edits_.push_back({e, 0, s});
  } catch (const Failure& f) {
    return "append " + path_text(path) + ": " + f.why;
  } catch (const YAML::Exception& ex) {
    return "append " + path_text(path) + ": " + ex.msg;
  }
  return std::nullopt;
}

std::optional<std::string> YamlEditor::insert(const YamlPath& path, std::size_t index,
                                              const std::vector<std::pair<std::string, std::string>>& entry) {
  if (entry.empty()) return "insert: an empty entry";
  Impl im{text_, bom_};
  const auto where = path_text(path) + "[" + std::to_string(index) + "]";
  try {
    const YAML::Node root = YAML::Load(text_);
    const auto found = walk(root, path, path.size());
    if (!found || found->IsNull() || (found->IsSequence() && index == found->size())) return append(path, entry);
    const YAML::Node& seq = *found;
    if (!seq.IsSequence()) return "insert " + where + ": " + path_text(path) + " is not a list";
    if (index > seq.size())
      return "insert " + where + ": the list has " + std::to_string(seq.size()) + " entries (insert at 0.." +
             std::to_string(seq.size()) + ")";
    const YAML::Node item = seq[index];
    if (item.IsNull()) return "insert " + where + ": an empty item has no place to insert before";
    const std::size_t s = im.start(item);
    if (flow_parent(seq)) {
      std::string flow = "{ ";
      for (std::size_t i = 0; i < entry.size(); ++i) flow += (i ? ", " : "") + entry[i].first + ": " + entry[i].second;
      edits_.push_back({s, 0, flow + " }, "});
      return std::nullopt;
    }
    // The item's dash, alone on the start of its line (after the indentation).
    std::size_t dash = s;
    while (dash > 0 && is_space(text_[dash - 1])) --dash;
    if (dash == 0 || text_[dash - 1] != '-') return "insert " + where + ": the item does not start with '- '";
    --dash;
    std::size_t line = dash;
    while (line > 0 && text_[line - 1] != '\n') --line;
    for (std::size_t i = line; i < dash; ++i)
      if (!is_space(text_[i])) return "insert " + where + ": the item does not start its own line";
    const std::size_t column = dash - line;
    // Comment lines right above it, at the dashes' column, describe it: the entry goes above them.
    while (line > 0) {
      std::size_t prev = line - 1;
      while (prev > 0 && text_[prev - 1] != '\n') --prev;
      std::size_t j = prev;
      while (j < line - 1 && is_space(text_[j])) ++j;
      if (j - prev != column || text_[j] != '#') break;
      line = prev;
    }
    const std::string indent(column, ' ');
    std::string lines;
    for (std::size_t i = 0; i < entry.size(); ++i)
      lines += indent + (i ? "  " : "- ") + entry[i].first + ": " + entry[i].second + "\n";
    edits_.push_back({line, 0, lines});
  } catch (const Failure& f) {
    return "insert " + where + ": " + f.why;
  } catch (const YAML::Exception& ex) {
    return "insert " + where + ": " + ex.msg;
  }
  return std::nullopt;
}

std::string YamlEditor::result() const {
  auto sorted = edits_;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Edit& a, const Edit& b) { return a.pos < b.pos; });
  std::string out;
  out.reserve(text_.size() + 256);
  std::size_t at = 0;
  for (const auto& e : sorted) {
    out.append(text_, at, e.pos - at);
    out += e.text;
    at = e.pos + e.len;
  }
  out.append(text_, at, std::string::npos);
  return out;
}

std::string flow_number(double v) { return number_text(v); }

std::string flow_scalar(std::string_view s) {
  static const char* const reserved[] = {"true", "false", "yes", "no", "on", "off", "null", "y", "n", "~"};
  bool plain = !s.empty() && (std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_' || s[0] == '/');
  for (char c : s)
    plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '.' || c == '-');
  if (plain) {
    std::string lower(s);
    for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const char* r : reserved) plain = plain && lower != r;
  }
  if (plain) return std::string(s);
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      q += '\\';
      q += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      q += buf;
    } else {
      q += c;
    }
  }
  return q + "\"";
}

std::string flow_text(const FlowValue& value) {
  if (const auto* d = std::get_if<double>(&value.v)) return flow_number(*d);
  if (const auto* s = std::get_if<std::string>(&value.v)) return flow_scalar(*s);
  if (const auto* list = std::get_if<std::vector<FlowValue>>(&value.v)) {
    std::string out = "[";
    for (std::size_t i = 0; i < list->size(); ++i) out += (i ? ", " : "") + flow_text((*list)[i]);
    return out + "]";
  }
  const auto& map = std::get<std::vector<std::pair<std::string, FlowValue>>>(value.v);
  if (map.empty()) return "{}";
  std::string out = "{ ";
  for (std::size_t i = 0; i < map.size(); ++i) out += (i ? ", " : "") + flow_scalar(map[i].first) + ": " + flow_text(map[i].second);
  return out + " }";
}

std::string flow_pairs(const std::vector<std::pair<double, double>>& points) {
  std::string out = "[";
  for (std::size_t i = 0; i < points.size(); ++i)
    out += (i ? ", [" : "[") + flow_number(points[i].first) + ", " + flow_number(points[i].second) + "]";
  return out + "]";
}

}  // namespace pb::config
