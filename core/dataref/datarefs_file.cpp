#include "dataref/datarefs_file.hpp"

#include <charconv>

namespace pb {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The next whitespace-separated field of `rest` (tabs or runs of spaces), advancing it.
std::string_view field(std::string_view& rest) {
  std::size_t i = 0;
  while (i < rest.size() && is_space(rest[i])) ++i;
  std::size_t j = i;
  while (j < rest.size() && !is_space(rest[j])) ++j;
  const auto f = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return f;
}

// "float[16]" -> 16, "float" -> 0, a bad size -> -1.
int array_size(std::string_view type) {
  const auto open = type.find('[');
  if (open == std::string_view::npos) return 0;
  if (type.back() != ']') return -1;
  int n = 0;
  const auto digits = type.substr(open + 1, type.size() - open - 2);
  auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc() || p != digits.data() + digits.size() || n <= 0) return -1;
  return n;
}

bool known_base(std::string_view type) {
  const auto base = type.substr(0, type.find('['));
  return base == "int" || base == "float" || base == "double" || base == "byte" || base == "string" || base == "data";
}

}  // namespace

std::optional<DatarefsFile> DatarefsFile::parse(std::string_view text, const std::string& file, Diagnostics& diags) {
  DatarefsFile out;
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  int line = 0;
  std::size_t start = 0;
  std::size_t bad = 0;
  while (start < text.size()) {
    auto nl = text.find('\n', start);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view l = text.substr(start, nl - start);
    start = nl + 1;
    ++line;
    std::string_view rest = l;
    const auto name = field(rest);
    if (name.empty()) continue;
    // The version line: "2 1208 ..." (a number where a name stands).
    if (line == 1 && name.find('/') == std::string_view::npos) {
      out.version_ = std::string(l.substr(0, l.find_last_not_of(" \t\r") + 1));
      continue;
    }
    const auto type = field(rest);
    const auto writable = field(rest);
    const int n = array_size(type);
    if (type.empty() || n < 0 || !known_base(type) || (writable != "y" && writable != "n")) {
      if (++bad <= 5)
        diags.warning({file, line, 1}, "not a DataRefs.txt line (expected NAME TYPE y|n UNITS DESCRIPTION), skipped");
      continue;
    }
    DatarefInfo d;
    d.name = std::string(name);
    d.type = std::string(type);
    d.array_size = n;
    d.writable = writable == "y";
    d.units = std::string(field(rest));
    d.line = line;
    out.index_.emplace(d.name, out.entries_.size());
    out.names_.push_back(d.name);
    out.entries_.push_back(std::move(d));
  }
  if (bad > 5) diags.warning({file, 0, 0}, std::to_string(bad) + " lines were not DataRefs.txt lines, skipped");
  if (out.entries_.empty()) {
    diags.error({file, 0, 0}, "has no datarefs: expected X-Plane's DataRefs.txt (Resources/plugins/DataRefs.txt), "
                              "lines of NAME TYPE y|n UNITS DESCRIPTION");
    return std::nullopt;
  }
  return out;
}

const DatarefInfo* DatarefsFile::find(std::string_view name) const {
  auto it = index_.find(std::string(name));
  return it == index_.end() ? nullptr : &entries_[it->second];
}

}  // namespace pb
