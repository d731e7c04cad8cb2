#pragma once
// What a 7-segment display of N digits shows for a text: one character per digit, left to
// right, and the decimal points as a bit per digit. The rules:
//   decimal points  a '.' (or ',') lights the point of the digit before it and takes no digit
//                   of its own ("118.250" on 6 digits: 118250 with the point after the 8); a
//                   point with no digit before it (leading, or after another point) gets a
//                   blank digit of its own.
//   blanking        the text is right-aligned: digits to its left are blank; a character a
//                   7-segment digit cannot show as such (anything but letters, digits, '-',
//                   '_' and space) is a blank digit.
//   overflow        a text that needs more digits than there are is not cut (a cut number is
//                   a wrong number: 1118.25 would read 118.25): every digit shows '-', and
//                   `overflow` says so.
// Also: a number written without a format, in as many digits as there are (fit_number).
// Pure, no allocation beyond the strings returned.
#include <cstdint>
#include <string>
#include <string_view>

namespace pb {

struct SegmentImage {
  std::string glyphs;        // exactly `digits` characters, leftmost first
  std::uint8_t points = 0;   // bit i: the point of glyph i (leftmost = bit 0)
  bool overflow = false;
  bool operator==(const SegmentImage&) const = default;
};

// digits: 1..8.
SegmentImage segment_image(std::string_view text, int digits);

// The value with as many decimals as fit (at most 6, trailing zeros dropped), e.g. 118.25 on
// 6 digits -> "118.25", 1234.5678 on 4 -> "1235", -0.5 on 4 -> "-0.5"; "" when even the
// integer part does not fit (segment_image then shows dashes).
std::string fit_number(double value, int digits);

}  // namespace pb
