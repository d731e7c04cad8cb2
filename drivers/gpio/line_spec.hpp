#pragma once
// Texts of the gpio family's settings, checked without a chip: a line (offset or name), a
// duration ("5ms"), and the channel names of a key matrix. Pure.
#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace pb::gpio {

// A line as the panel names it: an offset ("17") or the chip's name for it ("GPIO17").
// Which offset a name is can only be known from the chip (GpioChip::resolve at start).
struct LineRef {
  std::optional<unsigned> offset;
  std::string name;
  std::string text() const { return offset ? std::to_string(*offset) : name; }
  bool operator==(const LineRef&) const = default;
};

// Returns nullopt and sets `why` (what is valid) for an empty text, a negative number or one
// above 65535, or a name with spaces or control characters.
std::optional<LineRef> parse_line_ref(std::string_view text, std::string& why);

// "0", "5ms", "250us", "0.5s", "20 ms". A bare number other than 0 has no unit: an error, since
// seconds and milliseconds are both plausible. Range 0 .. 10 s.
std::optional<std::chrono::microseconds> parse_duration(std::string_view text, std::string& why);

// "keys.2.0": the key at row 2, column 0 of matrix "keys".
std::string matrix_key_channel(std::string_view matrix, std::size_t row, std::size_t column);

}  // namespace pb::gpio
