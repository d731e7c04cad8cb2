#pragma once
// Numbers in error messages, written the shortest way that reads back exactly ("0.5", not
// "0.500000", which std::to_string gives), so a message quotes what the user typed.
#include <string>

namespace pb {

std::string number_text(double v);

}  // namespace pb
