#pragma once
// Numbers in error messages, written the shortest way that reads back exactly ("0.5", not
// "0.500000", which std::to_string gives), so a message quotes what the user typed.
#include <string>

namespace pb {

std::string number_text(double v);
// A computed number (a range, an axis) to at most `decimals` decimals, trailing zeros dropped
// ("1.4142", "90", "0"; -0 is 0).
std::string rounded_text(double v, int decimals = 4);

}  // namespace pb
