#pragma once
// How input text and numbers appear inside messages: a token of a 10 MB junk line or one with
// control bytes must not flood or garble the terminal.
#include <string>
#include <string_view>

namespace pb::obj8 {

// At most 40 characters, non-printable bytes as \xNN, "..." when cut.
std::string display(std::string_view token);
// display() in single quotes.
std::string quoted(std::string_view token);
// Shortest form that reads back the same ("0.25", "1e-07").
std::string num(double v);

}  // namespace pb::obj8
