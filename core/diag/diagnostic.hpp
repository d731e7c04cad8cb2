#pragma once
// Diagnostics: what went wrong, where (FILE:LINE:COL, 1-based), and what would be valid.
// core never prints them; the daemon decides where they go.
#include <string>
#include <string_view>
#include <vector>

namespace pb {

struct SourcePos {
  std::string file;  // as the user named it; "-" for stdin
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;    // 1-based; 0 = unknown
};

enum class Severity { error, warning };

struct Diagnostic {
  Severity severity = Severity::error;
  SourcePos where;
  std::string message;
  std::string hint;  // what to change, where the cause is known; "" if none

  // "FILE:LINE:COL: error: MESSAGE" (the form compilers use, so editors can jump to it), with
  // "; HINT" when there is a hint: one line for logs and the journal (a message that lists
  // alternatives on further lines keeps them). render() (diag/render.hpp) is the form with
  // the source line and a caret, for a terminal.
  std::string format() const;
};

class Diagnostics {
 public:
  void error(SourcePos where, std::string message, std::string hint = {});
  void warning(SourcePos where, std::string message, std::string hint = {});
  void add(Diagnostic d) { items_.push_back(std::move(d)); }
  void append(const Diagnostics& other);

  bool has_errors() const;
  std::size_t error_count() const;
  std::size_t warning_count() const;
  // Every warning becomes an error (`check --strict`).
  void warnings_to_errors();
  const std::vector<Diagnostic>& items() const { return items_; }
  bool empty() const { return items_.empty(); }
  void clear() { items_.clear(); }
  // All of them, one per line, in the order they were found.
  std::string format() const;

 private:
  std::vector<Diagnostic> items_;
};

}  // namespace pb
