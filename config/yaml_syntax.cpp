// explain_yaml_error: finds the slip behind a YAML syntax error by reading the text the way a
// person would, line by line, with just enough of YAML's rules (quotes, flow brackets,
// comments, block scalars, indentation) to tell the usual causes apart.
#include "config/yaml_syntax.hpp"

#include <algorithm>
#include <optional>
#include <vector>

namespace pb::config {

namespace {

struct Pos {
  int line = 0;    // 1-based
  int column = 0;  // 1-based byte column
};

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    auto nl = text.find('\n', start);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view l = text.substr(start, nl - start);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    lines.push_back(l);
    if (nl == text.size()) break;
    start = nl + 1;
  }
  if (lines.size() > 1 && lines.back().empty() && !text.empty() && text.back() == '\n') lines.pop_back();
  return lines;
}

std::size_t indent_of(std::string_view l) {
  std::size_t i = 0;
  while (i < l.size() && l[i] == ' ') ++i;
  return i;
}

// Blank or a comment only.
bool is_content(std::string_view l) {
  const auto i = l.find_first_not_of(" \t");
  return i != std::string_view::npos && l[i] != '#';
}

bool is_space(char c) { return c == ' ' || c == '\t'; }

// The state of the text's quotes and flow brackets, read from the start.
struct FlowScan {
  std::optional<Pos> open_quote;               // never closed
  char quote = 0;
  std::vector<std::pair<char, Pos>> open;      // brackets still open at the end
  std::optional<Pos> bad_close;                // a ']' or '}' that closes the other kind (or none)
  char bad_close_char = 0;
  std::optional<std::pair<char, Pos>> bad_close_opened;
  std::optional<Pos> index_token;              // a plain token with '[' in a flow collection
  std::string index_text, index_key;
};

FlowScan scan_flow(const std::vector<std::string_view>& lines) {
  FlowScan r;
  std::vector<std::pair<char, Pos>> stack;
  char quote = 0;
  Pos quote_at;
  std::optional<std::size_t> block_scalar;  // skip lines indented more than this
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const std::string_view l = lines[li];
    const int line = static_cast<int>(li) + 1;
    const std::size_t ind = indent_of(l);
    if (block_scalar && !quote && stack.empty()) {
      if (!is_content(l) || ind > *block_scalar) continue;
      block_scalar.reset();
    }
    bool value_start = stack.empty() && !quote;  // a block line starts a node
    bool token_start = true;
    std::size_t token_begin = 0;
    std::string last_key;
    std::size_t i = quote || !stack.empty() ? 0 : ind;
    for (; i < l.size(); ++i) {
      const char c = l[i];
      const Pos here{line, static_cast<int>(i) + 1};
      if (quote) {
        if (quote == '"' && c == '\\') {
          ++i;
        } else if (c == quote) {
          if (quote == '\'' && i + 1 < l.size() && l[i + 1] == '\'') ++i;  // '' is a quote inside
          else quote = 0, token_start = false, value_start = false;
        }
        continue;
      }
      if (c == '#' && (i == 0 || is_space(l[i - 1]))) break;  // a comment
      if (is_space(c)) {
        if (!stack.empty()) token_start = true;
        continue;
      }
      if (value_start || token_start) {
        if (c == '"' || c == '\'') {
          quote = c, quote_at = here;
          continue;
        }
        if (stack.empty() && value_start && c == '-' && (i + 1 == l.size() || is_space(l[i + 1]))) continue;  // "- "
        if (stack.empty() && value_start && (c == '|' || c == '>')) {
          block_scalar = ind;
          break;
        }
      }
      if (c == '[' || c == '{') {
        if (!stack.empty() && !token_start && !r.index_token) {
          // name[0] inside { } or [ ]: the '[' opens a list in the middle of a plain value.
          std::size_t end = l.find_first_of(",}] ", i);
          auto close = l.find(']', i);
          if (close != std::string_view::npos && (end == std::string_view::npos || close < end || l[end] == ']'))
            end = close + 1;
          r.index_token = Pos{line, static_cast<int>(token_begin) + 1};
          r.index_text = std::string(l.substr(token_begin, (end == std::string_view::npos ? l.size() : end) - token_begin));
          r.index_key = last_key;
          return r;
        }
        if (stack.empty() && !value_start) {  // '[' inside a plain value of block style is text
          token_start = false;
          continue;
        }
        stack.emplace_back(c, here);
        value_start = false, token_start = true;
        continue;
      }
      if ((c == ']' || c == '}') && !stack.empty()) {
        const char want = stack.back().first == '[' ? ']' : '}';
        if (c != want) {
          r.bad_close = here, r.bad_close_char = c, r.bad_close_opened = stack.back();
          return r;
        }
        stack.pop_back();
        token_start = false;
        continue;
      }
      if (c == ',' && !stack.empty()) {
        token_start = true;
        continue;
      }
      if (c == ':' && (i + 1 == l.size() || is_space(l[i + 1]) || (!stack.empty() && (l[i + 1] == ',' || l[i + 1] == '}')))) {
        last_key = std::string(l.substr(token_begin, i - token_begin));
        if (stack.empty()) value_start = true;
        token_start = true;
        continue;
      }
      if (token_start || value_start) token_begin = i;
      token_start = false, value_start = false;
    }
  }
  if (quote) r.open_quote = quote_at, r.quote = quote;
  r.open = stack;
  return r;
}

Diagnostic at(const std::string& file, Pos p, std::string message, std::string hint) {
  return {Severity::error, {file, p.line, p.column}, "YAML syntax: " + std::move(message), std::move(hint)};
}

// The previous line with content before line index `li` (0-based), or npos.
std::size_t previous_content(const std::vector<std::string_view>& lines, std::size_t li) {
  while (li > 0) {
    --li;
    if (is_content(lines[li])) return li;
  }
  return std::string_view::npos;
}

// The text of a line after its indentation and any "- ".
std::string_view body(std::string_view l, std::size_t* column) {
  std::size_t i = indent_of(l);
  while (i + 1 < l.size() && l[i] == '-' && l[i + 1] == ' ') {
    i += 2;
    while (i < l.size() && l[i] == ' ') ++i;
  }
  if (i + 1 == l.size() && l[i] == '-') ++i;
  *column = i;
  return l.substr(i);
}

// ": " (or ':' at the end) outside quotes, before any comment: where a key ends.
std::size_t key_colon(std::string_view b) {
  char quote = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const char c = b[i];
    if (quote) {
      if (c == quote) quote = 0;
      continue;
    }
    if ((c == '"' || c == '\'') && i == 0) quote = c;
    else if (c == '#' && i > 0 && is_space(b[i - 1])) return std::string_view::npos;
    else if (c == ':' && (i + 1 == b.size() || is_space(b[i + 1]))) return i;
  }
  return std::string_view::npos;
}

std::optional<Diagnostic> tab_in_indentation(const std::vector<std::string_view>& lines, std::size_t li,
                                             const std::string& file) {
  for (std::size_t k = li > 0 ? li - 1 : 0; k <= li && k < lines.size(); ++k) {
    const std::string_view l = lines[k];
    const auto first = l.find_first_not_of(" \t");
    if (first == std::string_view::npos || l[first] == '#') continue;
    if (const auto tab = l.substr(0, first).find('\t'); tab != std::string_view::npos)
      return at(file, {static_cast<int>(k) + 1, static_cast<int>(tab) + 1}, "a tab in the indentation",
                "YAML indents with spaces only: replace the tab with spaces");
  }
  return std::nullopt;
}

std::optional<Diagnostic> colon_in_value(const std::vector<std::string_view>& lines, std::size_t li, int column,
                                         const std::string& file) {
  const std::string_view l = lines[li];
  std::size_t col = 0;
  const std::string_view b = body(l, &col);
  const auto first = key_colon(b);
  if (first == std::string_view::npos) return std::nullopt;
  const std::string_view value = b.substr(first + 1);
  const auto second = key_colon(value.substr(value.find_first_not_of(' ') == std::string_view::npos ? 0 : value.find_first_not_of(' ')));
  if (second == std::string_view::npos) return std::nullopt;
  if (column <= static_cast<int>(col + first + 1)) return std::nullopt;  // the library stopped at the first colon
  std::string v(value.substr(value.find_first_not_of(' ')));
  if (auto hash = v.find(" #"); hash != std::string::npos) v.resize(hash);
  while (!v.empty() && v.back() == ' ') v.pop_back();
  const std::string key(b.substr(0, first));
  return at(file, {static_cast<int>(li) + 1, static_cast<int>(col + first + 3)}, "': ' inside a plain value",
            "quote the value: " + key + ": \"" + v + "\"");
}

std::optional<Diagnostic> missing_colon(const std::vector<std::string_view>& lines, std::size_t li,
                                        const std::string& file) {
  const std::size_t p = previous_content(lines, li);
  if (p == std::string_view::npos) return std::nullopt;
  const std::string_view pl = lines[p];
  const std::size_t ind = indent_of(pl);
  if (ind < pl.size() && (pl[ind] == '-' || pl[ind] == '"' || pl[ind] == '\'' || pl[ind] == '[' || pl[ind] == '{'))
    return std::nullopt;
  if (key_colon(pl.substr(ind)) != std::string_view::npos) return std::nullopt;
  // Inside a block scalar or a flow collection the line is text: that is another cause.
  if (indent_of(lines[li]) < ind) return std::nullopt;
  std::string_view content = pl.substr(ind);
  if (auto hash = content.find(" #"); hash != std::string_view::npos) content = content.substr(0, hash);
  while (!content.empty() && is_space(content.back())) content.remove_suffix(1);
  const auto space = content.find(' ');
  const std::string key(content.substr(0, space));
  std::string hint = space == std::string_view::npos
                         ? "a key ends with ':': " + key + ":"
                         : "a key is followed by ':' and a space: " + key + ": " +
                               std::string(content.substr(content.find_first_not_of(' ', space)));
  return at(file, {static_cast<int>(p) + 1, static_cast<int>(ind + key.size()) + 1}, "missing ':' after '" + key + "'",
            std::move(hint));
}

// The indentations line li may have: its previous line's (and that line's content column when
// it is a list item), anything deeper when the previous line opens a block (ends with ':'),
// and the levels of the blocks around it.
std::optional<Diagnostic> bad_indentation(const std::vector<std::string_view>& lines, std::size_t li,
                                          const std::string& file) {
  const std::size_t p = previous_content(lines, li);
  if (p == std::string_view::npos) return std::nullopt;
  const std::string_view l = lines[li];
  const std::size_t i = indent_of(l);
  const bool item = i < l.size() && l[i] == '-';
  std::size_t pcol = 0;
  const std::string_view pbody = body(lines[p], &pcol);
  const std::size_t pind = indent_of(lines[p]);
  const bool p_item = pcol > pind;
  const auto pcolon = key_colon(pbody);
  const bool opens = pcolon != std::string_view::npos && pbody.find_first_not_of(' ', pcolon + 1) == std::string_view::npos;
  if (opens && i > pind) return std::nullopt;  // a new block under the key
  struct Level {
    std::size_t indent;
    std::size_t line;  // 0-based
    bool item_only;    // only a "- " may stand there
  };
  std::vector<Level> levels;
  if (p_item) levels.push_back({pind, p, true}), levels.push_back({pcol, p, false});
  else levels.push_back({pind, p, false});
  std::size_t floor = pind;
  for (std::size_t k = p; k-- > 0 && floor > 0;) {
    if (!is_content(lines[k])) continue;
    const std::size_t ki = indent_of(lines[k]);
    if (ki >= floor) continue;
    std::size_t kc = 0;
    body(lines[k], &kc);
    if (kc > ki && kc < floor) levels.push_back({kc, k, false});
    levels.push_back({ki, k, kc > ki});
    floor = ki;
  }
  for (const auto& lv : levels)
    if (lv.indent == i && (item || !lv.item_only)) return std::nullopt;
  // The level it was most likely meant for: the nearest one a line of its kind may take.
  const Level* best = nullptr;
  for (const auto& lv : levels) {
    if (lv.item_only && !item) continue;
    const auto d = lv.indent > i ? lv.indent - i : i - lv.indent;
    const auto bd = best ? (best->indent > i ? best->indent - i : i - best->indent) : ~std::size_t{0};
    if (d < bd) best = &lv;
  }
  if (!best) return std::nullopt;
  std::size_t bc = 0;
  std::string_view bbody = body(lines[best->line], &bc);
  if (best->indent != bc) bbody = lines[best->line].substr(best->indent);
  std::string like(bbody.substr(0, std::min(bbody.size(), key_colon(bbody) == std::string_view::npos
                                                              ? bbody.size()
                                                              : key_colon(bbody) + 1)));
  if (like.size() > 30) like = like.substr(0, 27) + "...";
  std::string hint = "indent it " + std::to_string(best->indent) + " spaces, like '" + like + "' on line " +
                     std::to_string(best->line + 1);
  if (i > (p_item ? pcol : pind) && !opens && pcolon != std::string_view::npos)
    hint += " (line " + std::to_string(p + 1) + " has its value already, so nothing can stand under it)";
  return at(file, {static_cast<int>(li) + 1, static_cast<int>(i) + 1},
            "inconsistent indentation: " + std::to_string(i) + " spaces here", std::move(hint));
}

}  // namespace

std::optional<Diagnostic> unclosed_quote(std::string_view text, const std::string& file) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  const FlowScan flow = scan_flow(split_lines(text));
  if (!flow.open_quote) return std::nullopt;
  return at(file, *flow.open_quote, std::string("this ") + flow.quote + " is never closed",
            std::string("end the text with ") + flow.quote + " (a quoted text may not run to the end of the file)");
}

Diagnostic explain_yaml_error(std::string_view text, const std::string& file, int line, int column,
                              const std::string& library_message) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  const auto lines = split_lines(text);
  const Pos mark{line + 1, column + 1};
  // The library may stop on the line after the slip, or at the end of the text.
  std::size_t li = static_cast<std::size_t>(std::max(0, line));
  if (li >= lines.size()) li = lines.empty() ? 0 : lines.size() - 1;
  Diagnostic fallback{Severity::error, {file, mark.line, mark.column}, "YAML syntax: " + library_message, {}};
  if (lines.empty()) return fallback;

  if (auto d = tab_in_indentation(lines, li, file)) return *d;
  const FlowScan flow = scan_flow(lines);
  if (flow.index_token && flow.index_token->line <= mark.line) {
    const std::string key = flow.index_key.empty() ? "" : flow.index_key + ": ";
    return at(file, *flow.index_token,
              "'" + flow.index_text + "' inside { } or [ ]: its '[' starts a list there",
              "quote it: " + key + "\"" + flow.index_text + "\" (or write the entry in block style, one key per line)");
  }
  if (flow.bad_close) {
    const char want = flow.bad_close_opened->first == '[' ? ']' : '}';
    return at(file, *flow.bad_close,
              std::string("'") + flow.bad_close_char + "' closes the '" + flow.bad_close_opened->first + "' of line " +
                  std::to_string(flow.bad_close_opened->second.line),
              std::string("close it with '") + want + "'");
  }
  if (flow.open_quote) {
    return at(file, *flow.open_quote, std::string("this ") + flow.quote + " is never closed",
              std::string("end the text with ") + flow.quote + " (a quoted text may not run to the end of the file)");
  }
  if (!flow.open.empty()) {
    const auto& [c, p] = flow.open.front();
    return at(file, p, std::string("this '") + c + "' is never closed",
              std::string("add the matching '") + (c == '[' ? ']' : '}') + "'");
  }
  if (li < lines.size()) {
    if (auto d = colon_in_value(lines, li, mark.column, file)) return *d;
    if (auto d = missing_colon(lines, li, file)) return *d;
    if (auto d = bad_indentation(lines, li, file)) return *d;
  }
  return fallback;
}

}  // namespace pb::config
