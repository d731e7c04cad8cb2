#include "diag/render.hpp"

#include <cstdio>
#include <vector>

namespace pb {

namespace {

constexpr std::size_t kTab = 8;
constexpr std::size_t kMaxShown = 160;  // display columns of a source line shown

// Line `n` (1-based) of text, without its line ending; nullopt-like empty + false if absent.
bool line_of(std::string_view text, int n, std::string_view* out) {
  if (n <= 0) return false;
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::size_t start = 0;
  for (int i = 1; i < n; ++i) {
    const auto nl = text.find('\n', start);
    if (nl == std::string_view::npos) return false;
    start = nl + 1;
  }
  if (start > text.size() || (start == text.size() && n > 1 && text.back() == '\n')) return false;
  auto end = text.find('\n', start);
  if (end == std::string_view::npos) end = text.size();
  std::string_view line = text.substr(start, end - start);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  *out = line;
  return true;
}

// The line as displayed (tabs expanded, control bytes as '?') and the display column of
// each byte offset up to the end.
struct Shown {
  std::string text;
  std::vector<std::size_t> column;  // per byte of the line, plus one past the end
};

Shown expand(std::string_view line) {
  Shown s;
  std::size_t col = 0;
  for (unsigned char c : line) {
    s.column.push_back(col);
    if (c == '\t') {
      const std::size_t next = (col / kTab + 1) * kTab;
      s.text.append(next - col, ' ');
      col = next;
    } else if (c < 0x20 || c == 0x7f) {
      s.text += '?';
      ++col;
    } else {
      s.text += static_cast<char>(c);
      if ((c & 0xC0) != 0x80) ++col;  // a UTF-8 continuation byte adds no column
    }
  }
  s.column.push_back(col);
  return s;
}

// The display text cut to kMaxShown columns around `at` (ASCII-safe cut: by bytes of the
// expanded text, which for a long line is nearly always ASCII).
void cut(std::string& text, std::size_t& at) {
  if (text.size() <= kMaxShown) return;
  std::size_t from = at > kMaxShown / 2 ? at - kMaxShown / 2 : 0;
  if (from + kMaxShown > text.size()) from = text.size() - kMaxShown;
  std::string out = text.substr(from, kMaxShown);
  if (from > 0) out.replace(0, 3, "...");
  if (from + kMaxShown < text.size()) out.replace(out.size() - 3, 3, "...");
  text = std::move(out);
  at -= from;
}

}  // namespace

std::string render(const Diagnostic& d, std::string_view source, bool colour) {
  Diagnostic head = d;
  head.hint.clear();
  std::string out = head.format() + '\n';
  auto paint = [colour](const char* code, const std::string& text) {
    return colour ? std::string("\x1b[") + code + "m" + text + "\x1b[0m" : text;
  };
  if (colour) {
    const std::string word = d.severity == Severity::error ? "error:" : "warning:";
    const auto at = out.find(" " + word + " ");
    if (at != std::string::npos)
      out.replace(at + 1, word.size(), paint(d.severity == Severity::error ? "1;31" : "1;35", word));
  }
  std::string_view line;
  if (!source.empty() && line_of(source, d.where.line, &line)) {
    Shown s = expand(line);
    const std::size_t byte = d.where.column > 0 ? static_cast<std::size_t>(d.where.column - 1) : 0;
    std::size_t at = byte < s.column.size() ? s.column[byte] : s.column.back();
    std::string shown = s.text;
    cut(shown, at);
    char gutter[32];
    std::snprintf(gutter, sizeof gutter, "%5d | ", d.where.line);
    out += gutter + shown + '\n';
    if (d.where.column > 0) out += "      | " + std::string(at, ' ') + paint("1;32", "^") + "\n";
  }
  if (!d.hint.empty()) out += paint("1;36", "hint:") + " " + d.hint + '\n';
  return out;
}

}  // namespace pb
