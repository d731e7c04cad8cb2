#pragma once
// Counts in messages: "1 input", "2 inputs", "0 errors". One helper, so no message says
// "1 inputs" or "(1 error(s))".
#include <cstddef>
#include <string>
#include <string_view>

namespace pb {

// n and its noun in the right number; the plural is noun + "s" unless given ("1 entry", "2 entries").
inline std::string count_of(std::size_t n, std::string_view noun, std::string_view plural = {}) {
  std::string s = std::to_string(n) + " ";
  if (n == 1) s += noun;
  else if (!plural.empty()) s += plural;
  else (s += noun) += 's';
  return s;
}

}  // namespace pb
