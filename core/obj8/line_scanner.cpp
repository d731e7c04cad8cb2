#include "obj8/line_scanner.hpp"

#include <climits>
#include <cstring>

namespace pb::obj8 {

namespace {
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }
int column_of(std::size_t offset) { return offset >= INT_MAX ? INT_MAX : static_cast<int>(offset) + 1; }
}  // namespace

LineScanner::LineScanner(std::string_view text) : text_(text) {
  if (text_.starts_with("\xEF\xBB\xBF")) pos_ = 3;  // UTF-8 BOM (R0)
}

bool LineScanner::next() {
  if (pos_ >= text_.size()) return false;
  const char* begin = text_.data() + pos_;
  std::size_t left = text_.size() - pos_;
  const void* nl = std::memchr(begin, '\n', left);
  std::size_t len = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : left;
  pos_ += len + 1;
  if (line_ < INT_MAX) ++line_;
  if (len > 0 && begin[len - 1] == '\r') --len;
  cur_ = std::string_view(begin, len);

  std::size_t i = 0;
  while (i < len && (begin[i] == ' ' || begin[i] == '\t')) ++i;
  std::size_t start = i;
  comment_ = i < len && begin[i] == '#';
  if (comment_) {
    first_ = {{}, column_of(i)};
    after_first_ = len;
    return true;
  }
  while (i < len && !is_space(begin[i]) && begin[i] != '#') ++i;
  first_ = {cur_.substr(start, i - start), column_of(start)};
  after_first_ = i;
  return true;
}

std::size_t LineScanner::rest_impl(Token* out, std::size_t max) const {
  std::size_t n = 0, i = after_first_, len = cur_.size();
  const char* s = cur_.data();
  if (i < len && s[i] == '#') return 0;
  while (n < max) {
    while (i < len && is_space(s[i])) ++i;
    if (i >= len || s[i] == '#') break;
    std::size_t start = i;
    while (i < len && !is_space(s[i]) && s[i] != '#') ++i;
    out[n++] = {cur_.substr(start, i - start), column_of(start)};
    if (i < len && s[i] == '#') break;
  }
  return n;
}

}  // namespace pb::obj8
