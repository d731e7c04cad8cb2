#include "io/segment_text.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

namespace pb {

namespace {

bool shows(char c) {
  return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '-' || c == '_' || c == ' ';
}

}  // namespace

SegmentImage segment_image(std::string_view text, int digits) {
  digits = digits < 1 ? 1 : digits > 8 ? 8 : digits;
  struct Cell {
    char c;
    bool point;
  };
  std::vector<Cell> cells;
  cells.reserve(text.size());
  for (char c : text) {
    if (c == '.' || c == ',') {
      if (!cells.empty() && !cells.back().point) cells.back().point = true;
      else cells.push_back({' ', true});
      continue;
    }
    cells.push_back({shows(c) ? c : ' ', false});
  }
  SegmentImage img;
  const auto n = static_cast<std::size_t>(digits);
  if (cells.size() > n) {
    img.glyphs.assign(n, '-');
    img.overflow = true;
    return img;
  }
  img.glyphs.assign(n - cells.size(), ' ');
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::size_t pos = n - cells.size() + i;
    img.glyphs += cells[i].c;
    if (cells[i].point) img.points = static_cast<std::uint8_t>(img.points | (1u << pos));
  }
  return img;
}

std::string fit_number(double value, int digits) {
  if (!std::isfinite(value)) return "";
  for (int decimals = 6; decimals >= 0; --decimals) {
    char buf[64];
    const int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
    if (n <= 0 || n >= static_cast<int>(sizeof buf)) continue;
    std::string s(buf, static_cast<std::size_t>(n));
    if (decimals > 0) {  // drop trailing zeros, then a trailing point
      while (!s.empty() && s.back() == '0') s.pop_back();
      if (!s.empty() && s.back() == '.') s.pop_back();
    }
    if (s == "-0") s = "0";
    // The point shares a digit, so it does not count.
    const std::size_t needed = s.size() - (s.find('.') != std::string::npos ? 1 : 0);
    if (needed <= static_cast<std::size_t>(digits)) return s;
  }
  return "";
}

}  // namespace pb
