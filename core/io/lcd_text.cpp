#include "io/lcd_text.hpp"

namespace pb {

std::string lcd_line(std::string_view text, int columns) {
  const auto width = static_cast<std::size_t>(columns < 0 ? 0 : columns);
  std::string out;
  out.reserve(width);
  for (char c : text) {
    if (out.size() == width) break;
    const auto u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7F) ? c : ' ';
  }
  out.resize(width, ' ');
  return out;
}

std::string lcd_image(std::string_view text, int columns, int lines) {
  std::string out;
  for (int line = 0; line < lines; ++line) {
    const auto nl = text.find('\n');
    out += lcd_line(text.substr(0, nl), columns);
    text = nl == std::string_view::npos ? std::string_view() : text.substr(nl + 1);
  }
  return out;
}

}  // namespace pb
