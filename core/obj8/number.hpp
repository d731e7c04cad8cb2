#pragma once
// Number tokens of OBJ8 lines (R0b): the whole token must be one number in full floating-point
// syntax ("1e-3", ".25", "-0", "+2"); "1.2.3", "1,5", "nan", "inf" and out-of-range values
// are not numbers.
#include <optional>
#include <string_view>

namespace pb::obj8 {

std::optional<double> parse_number(std::string_view token);
// Whole numbers (TRIS offset count): digits with an optional sign, no fraction.
std::optional<long long> parse_integer(std::string_view token);

}  // namespace pb::obj8
