#include "dataref/dataref_table.hpp"

#include <charconv>

namespace pb {

namespace {
bool bad_char(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\0'; }
}  // namespace

std::optional<DatarefName> parse_dataref_name(std::string_view text, std::string* why) {
  auto fail = [&](const char* msg) -> std::optional<DatarefName> {
    if (why) *why = msg;
    return std::nullopt;
  };
  if (text.empty()) return fail("a dataref name is empty; write e.g. sim/cockpit2/gauges/indicators/airspeed_kts_pilot");
  for (char c : text)
    if (bad_char(c)) return fail("a dataref name has no spaces or control characters");
  DatarefName out{text, -1};
  auto open = text.find('[');
  if (open == std::string_view::npos) {
    if (text.find(']') != std::string_view::npos) return fail("']' without '[' in dataref name");
    return out;
  }
  if (open == 0) return fail("a dataref name starts with its path, not '['");
  if (text.back() != ']') return fail("an array element is written name[i], with ']' last");
  auto digits = text.substr(open + 1, text.size() - open - 2);
  int index = -1;
  auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  if (digits.empty() || ec != std::errc() || p != digits.data() + digits.size() || index < 0)
    return fail("an array index is a whole number 0 or more, as in name[3]");
  out.base = text.substr(0, open);
  out.index = index;
  return out;
}

bool is_null_dataref(std::string_view text) { return text.empty() || text == "none" || text == "no_ref"; }

DatarefId DatarefTable::intern(std::string_view name) {
  if (auto it = ids_.find(name); it != ids_.end()) return it->second;
  auto id = static_cast<DatarefId>(names_.size());
  names_.emplace_back(name);
  ids_.emplace(names_.back(), id);
  return id;
}

std::optional<DatarefId> DatarefTable::find(std::string_view name) const {
  if (auto it = ids_.find(name); it != ids_.end()) return it->second;
  return std::nullopt;
}

}  // namespace pb
