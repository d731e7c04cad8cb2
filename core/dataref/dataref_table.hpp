#pragma once
// The interning table of dataref names. Every name ("name" or "name[i]") that a panel, an OBJ8
// file or a link mentions is interned once at load and from then on is a small integer, so the
// evaluation path never hashes or compares strings.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace pb {

using DatarefId = std::uint32_t;
inline constexpr DatarefId kNoDataref = 0xFFFFFFFFu;

// "sim/foo[3]" -> {base "sim/foo", index 3}; "sim/foo" -> {base "sim/foo", index -1}.
struct DatarefName {
  std::string_view base;
  int index = -1;  // -1: not an array element
};

// nullopt with *why set when the text is not a valid dataref name (empty, spaces, bad [i]).
std::optional<DatarefName> parse_dataref_name(std::string_view text, std::string* why = nullptr);

// True for the names OBJ8 uses for "no dataref" (R5): empty, "none", "no_ref".
bool is_null_dataref(std::string_view text);

class DatarefTable {
 public:
  // Returns the id of the canonical spelling of `name` (no spaces; "x[ 2 ]" is not accepted:
  // callers validate with parse_dataref_name first).
  DatarefId intern(std::string_view name);
  std::optional<DatarefId> find(std::string_view name) const;
  const std::string& name(DatarefId id) const { return names_.at(id); }
  std::size_t size() const { return names_.size(); }

 private:
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::unordered_map<std::string, DatarefId, Hash, std::equal_to<>> ids_;
  std::vector<std::string> names_;
};

}  // namespace pb
