#include "config/yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace pb::config {

SourcePos pos_of(const YAML::Node& node, const std::string& file) {
  // yaml-cpp marks are 0-based; editors and compilers count from 1.
  if (!node.IsDefined()) return {file, 0, 0};
  const auto m = node.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  if (n.IsNull()) return "nothing";
  return "an undefined value";
}

std::string join_options(const std::vector<std::string>& options) {
  std::string out;
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (i) out += i + 1 == options.size() ? " or " : ", ";
    out += options[i];
  }
  return out;
}

std::string range_text(std::optional<double> min, std::optional<double> max) {
  auto num = [](double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  if (min && max) return "from " + num(*min) + " to " + num(*max);
  if (min) return num(*min) + " or more";
  if (max) return num(*max) + " or less";
  return "";
}

}  // namespace

std::string closest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const auto d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  auto c = closest(word, candidates);
  return c.empty() ? std::string() : " (did you mean '" + c + "'?)";
}

std::optional<double> to_number(const YAML::Node& n, const std::string& file, Diagnostics& d,
                                const std::string& what) {
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    double v = 0;
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (b != e && *b == '+') ++b;
    auto [p, ec] = std::from_chars(b, e, v);
    if (ec == std::errc() && p == e && std::isfinite(v)) return v;
    // YAML allows hex integers for ids and addresses (0x068e).
    if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
      unsigned long long u = 0;
      auto [p2, ec2] = std::from_chars(s.data() + 2, e, u, 16);
      if (ec2 == std::errc() && p2 == e) return static_cast<double>(u);
    }
  }
  d.error(pos_of(n, file), what + ": expected a number, got " + describe(n));
  return std::nullopt;
}

std::optional<std::string> to_string(const YAML::Node& n, const std::string& file, Diagnostics& d,
                                     const std::string& what) {
  if (n.IsScalar()) return n.Scalar();
  d.error(pos_of(n, file), what + ": expected a text value, got " + describe(n));
  return std::nullopt;
}

namespace {
// yaml-cpp's absent ("zombie") nodes throw on most operations, assignment and reset() included,
// so an absent or empty section is replaced by a fresh empty mapping before it is stored.
YAML::Node usable(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return YAML::Node(YAML::NodeType::Map);
  return n;
}
}  // namespace

MapReader::MapReader(YAML::Node node, std::string file, Diagnostics& diags, std::string path)
    : node_(usable(node)), file_(std::move(file)), diags_(&diags), path_(std::move(path)) {
  valid_ = node_.IsMap();
  if (!valid_)
    diags_->error(pos_of(node_, file_), label() + ": expected a mapping of key: value, got " + describe(node_));
  else
    check_unique_keys(node_, file_, *diags_, label());
}

bool check_unique_keys(const YAML::Node& map, const std::string& file, Diagnostics& d, const std::string& path) {
  if (!map.IsMap()) return true;
  std::vector<std::pair<std::string, SourcePos>> seen;
  bool unique = true;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) continue;
    const std::string& k = kv.first.Scalar();
    const auto pos = pos_of(kv.first, file);
    auto it = std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == k; });
    if (it == seen.end()) {
      seen.emplace_back(k, pos);
      continue;
    }
    unique = false;
    d.error(pos, path + ": duplicate key '" + k + "' (first at line " + std::to_string(it->second.line) +
                     "); a key appears once in a mapping");
  }
  return unique;
}

YAML::Node MapReader::lookup(std::string_view key) const {
  // Through a const node: a non-const operator[] on yaml-cpp nodes may insert the key.
  const YAML::Node& n = node_;
  return n[std::string(key)];
}

SourcePos MapReader::where() const { return pos_of(node_, file_); }

SourcePos MapReader::where(std::string_view key) const {
  if (valid_)
    if (auto v = lookup(key); v.IsDefined()) return pos_of(v, file_);
  return where();
}

bool MapReader::has(std::string_view key) const {
  if (!valid_) return false;
  auto v = lookup(key);
  return v.IsDefined() && !v.IsNull();
}

YAML::Node MapReader::node(std::string_view key, Need need) {
  known_.emplace(key);
  if (!valid_) return YAML::Node();
  YAML::Node v = lookup(key);
  if ((!v.IsDefined() || v.IsNull()) && need == Need::required)
    diags_->error(where(), label() + ": missing required key '" + std::string(key) + "'");
  // An absent key gives a null node, never yaml-cpp's "zombie" node that throws when asked
  // anything but IsDefined().
  if (!v.IsDefined()) return YAML::Node();
  return v;
}

void MapReader::allow(std::initializer_list<std::string_view> keys) {
  for (auto k : keys) known_.emplace(k);
}

std::optional<double> MapReader::number(std::string_view key, Need need, std::optional<double> min,
                                        std::optional<double> max) {
  auto n = node(key, need);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  auto v = to_number(n, file_, *diags_, key_path(key));
  if (!v) return std::nullopt;
  if ((min && *v < *min) || (max && *v > *max)) {
    diags_->error(pos_of(n, file_), key_path(key) + ": " + n.Scalar() + " is out of range; valid: " +
                                        range_text(min, max));
    return std::nullopt;
  }
  return v;
}

std::optional<long long> MapReader::integer(std::string_view key, Need need, std::optional<long long> min,
                                            std::optional<long long> max) {
  auto n = node(key, need);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  auto v = to_number(n, file_, *diags_, key_path(key));
  if (!v) return std::nullopt;
  if (*v != std::floor(*v)) {
    diags_->error(pos_of(n, file_), key_path(key) + ": expected a whole number, got " + n.Scalar());
    return std::nullopt;
  }
  auto i = static_cast<long long>(*v);
  if ((min && i < *min) || (max && i > *max)) {
    diags_->error(pos_of(n, file_),
                  key_path(key) + ": " + n.Scalar() + " is out of range; valid: " +
                      range_text(min ? std::optional<double>(double(*min)) : std::nullopt,
                                 max ? std::optional<double>(double(*max)) : std::nullopt));
    return std::nullopt;
  }
  return i;
}

std::optional<std::string> MapReader::string(std::string_view key, Need need) {
  auto n = node(key, need);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  return to_string(n, file_, *diags_, key_path(key));
}

std::optional<bool> MapReader::boolean(std::string_view key, Need need) {
  auto n = node(key, need);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  if (n.IsScalar()) {
    const auto& s = n.Scalar();
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  diags_->error(pos_of(n, file_), key_path(key) + ": expected true or false, got " + describe(n));
  return std::nullopt;
}

std::optional<std::string> MapReader::choice(std::string_view key, const std::vector<std::string>& options,
                                             Need need) {
  auto n = node(key, need);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  auto s = to_string(n, file_, *diags_, key_path(key));
  if (!s) return std::nullopt;
  if (std::find(options.begin(), options.end(), *s) != options.end()) return s;
  diags_->error(pos_of(n, file_), key_path(key) + ": unknown value '" + *s + "'" + did_you_mean(*s, options) +
                                      "; valid: " + join_options(options));
  return std::nullopt;
}

std::optional<std::vector<std::pair<double, double>>> MapReader::pairs(std::string_view key, Need need,
                                                                       std::size_t min_points) {
  auto n = node(key, need);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  const std::string what = key_path(key);
  if (!n.IsSequence()) {
    diags_->error(pos_of(n, file_), what + ": expected a list of [x, y] pairs, got " + describe(n));
    return std::nullopt;
  }
  std::vector<std::pair<double, double>> out;
  bool ok = true;
  for (const auto& item : n) {
    if (!item.IsSequence() || item.size() != 2) {
      diags_->error(pos_of(item, file_), what + ": each point is a pair [x, y], got " + describe(item));
      ok = false;
      continue;
    }
    auto x = to_number(item[0], file_, *diags_, what);
    auto y = to_number(item[1], file_, *diags_, what);
    if (x && y) out.emplace_back(*x, *y);
    else ok = false;
  }
  if (!ok) return std::nullopt;
  if (out.size() < min_points) {
    diags_->error(pos_of(n, file_), what + ": needs at least " + std::to_string(min_points) + " point" +
                                        (min_points == 1 ? "" : "s") + ", got " + std::to_string(out.size()));
    return std::nullopt;
  }
  return out;
}

MapReader MapReader::map(std::string_view key, Need need) {
  auto n = node(key, need);
  return MapReader(n, file_, *diags_, key_path(key));
}

void MapReader::finish() {
  if (!valid_) return;
  std::vector<std::string> known(known_.begin(), known_.end());
  for (const auto& kv : node_) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    if (known_.count(k)) continue;
    std::string msg = label() + ": unknown key '" + k + "'" + did_you_mean(k, known);
    if (!known.empty()) msg += "; valid keys: " + join_options(known);
    diags_->error(pos_of(kv.first, file_), msg);
  }
}

void MapReader::error(std::string_view key, const std::string& message) {
  diags_->error(where(key), key_path(key) + ": " + message);
}

void MapReader::error_at(const YAML::Node& node, const std::string& message) {
  diags_->error(pos_of(node, file_), message);
}

}  // namespace pb::config
