#pragma once
// Splits OBJ8 text into lines and tokens without allocating (R0): LF or CRLF ends a line,
// spaces and tabs separate tokens, '#' starts a comment. Most lines of a real file are
// geometry (VT, IDX10) that the reader skips after looking at the first token only, so the
// first token is found on its own and the rest of a line is tokenised only on request.
#include <array>
#include <cstddef>
#include <string_view>

namespace pb::obj8 {

struct Token {
  std::string_view text;
  int column = 0;  // 1-based byte column
};

class LineScanner {
 public:
  explicit LineScanner(std::string_view text);

  // Advances to the next line; false at end of input.
  bool next();
  int line() const { return line_; }
  // First token of the current line (empty for blank and comment-only lines).
  const Token& first() const { return first_; }
  // A comment-only line's text after its '#' (empty for any other line).
  std::string_view comment() const {
    return comment_ && first_.column > 0 ? cur_.substr(static_cast<std::size_t>(first_.column)) : std::string_view();
  }

  // Up to N tokens after the first one (comments cut), into `out`; returns how many. Stops
  // scanning once `out` is full, so a 10 MB line costs no more than its first tokens.
  template <std::size_t N>
  std::size_t rest(std::array<Token, N>& out) const {
    return rest_impl(out.data(), N);
  }

 private:
  std::size_t rest_impl(Token* out, std::size_t max) const;

  std::string_view text_;
  std::size_t pos_ = 0;          // start of the next line
  std::string_view cur_;         // the current line, without its line ending
  std::size_t after_first_ = 0;  // offset in cur_ just past the first token
  Token first_;
  bool comment_ = false;
  int line_ = 0;
};

}  // namespace pb::obj8
