#pragma once
// A YAML syntax error, explained. yaml-cpp says "end of map not found" or "illegal map value";
// the cause is nearly always one of a few slips, found here by looking at the text around the
// error: a tab in the indentation, an unquoted name[0] inside { }, an unclosed quote or
// bracket, a ': ' inside a plain value, a missing ':' after a key, an inconsistent
// indentation. The diagnostic points at the cause (which may stand before where the library
// noticed it) and carries a hint saying what to write; an unknown cause keeps the library's
// message.
#include <optional>
#include <string>
#include <string_view>

#include "diag/diagnostic.hpp"

namespace pb::config {

// `line` and `column` are the library's 0-based mark.
Diagnostic explain_yaml_error(std::string_view text, const std::string& file, int line, int column,
                              const std::string& library_message);

// A quoted text that is never closed (yaml-cpp accepts one that runs to the end of the file).
std::optional<Diagnostic> unclosed_quote(std::string_view text, const std::string& file);

}  // namespace pb::config
