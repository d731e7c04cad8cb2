#pragma once
// Diagnostics as `check` prints them on a terminal, the way gcc does:
//
//   panel.yaml:7:24: error: YAML syntax: '[' inside { } starts a list
//       7 |   - { from: q/axis.Z, to: sim/x[0] }
//         |                            ^
//   hint: quote the value: to: "sim/x[0]"
//
// Diagnostic::format() stays the one-line form (logs, the journal, tests).
#include <string>
#include <string_view>

#include "diag/diagnostic.hpp"

namespace pb {

// `source` is the whole text of d.where.file ("" when unknown: no source line is shown). The
// message's further lines (alternatives, lists) follow its first line, then the source line
// (tabs expanded to 8 columns, a long line cut around the column), the caret, the hint. Ends
// with a newline.
// `colour`: the ANSI colours gcc uses (error: bold red, warning: bold magenta, the caret bold
// green, hint: bold cyan), for a terminal.
std::string render(const Diagnostic& d, std::string_view source, bool colour = false);

}  // namespace pb
