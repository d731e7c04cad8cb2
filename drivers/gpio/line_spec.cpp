#include "drivers/gpio/line_spec.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace pb::gpio {

std::optional<LineRef> parse_line_ref(std::string_view text, std::string& why) {
  if (text.empty()) {
    why = "expected a line offset (e.g. 17) or a line name (e.g. GPIO17), got an empty text";
    return std::nullopt;
  }
  const bool digits = std::all_of(text.begin(), text.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  if (digits || text.front() == '-' || text.front() == '+') {
    long long v = -1;
    auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || p != text.data() + text.size() || v < 0 || v > 65535) {
      why = "expected a line offset 0..65535 or a line name, got '" + std::string(text) + "'";
      return std::nullopt;
    }
    return LineRef{static_cast<unsigned>(v), {}};
  }
  for (char c : text)
    if (std::isspace(static_cast<unsigned char>(c)) || std::iscntrl(static_cast<unsigned char>(c))) {
      why = "a line name has no spaces or control characters, got '" + std::string(text) + "'";
      return std::nullopt;
    }
  return LineRef{std::nullopt, std::string(text)};
}

std::optional<std::chrono::microseconds> parse_duration(std::string_view text, std::string& why) {
  const std::string s(text);
  const char* begin = s.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  std::string_view unit(end);
  while (!unit.empty() && unit.front() == ' ') unit.remove_prefix(1);
  const auto bad = [&](const std::string& m) -> std::optional<std::chrono::microseconds> {
    why = m;
    return std::nullopt;
  };
  if (end == begin || !std::isfinite(v)) return bad("expected a duration such as 5ms, 250us or 0.02s, got '" + s + "'");
  double us;
  if (unit.empty()) {
    if (v != 0) return bad("a duration needs a unit (us, ms or s), e.g. " + s + "ms; got '" + s + "'");
    us = 0;
  } else if (unit == "us") {
    us = v;
  } else if (unit == "ms") {
    us = v * 1e3;
  } else if (unit == "s") {
    us = v * 1e6;
  } else {
    return bad("unknown unit '" + std::string(unit) + "' in '" + s + "'; units: us, ms, s");
  }
  if (us < 0 || us > 10e6) return bad("expected a duration of 0 .. 10s, got '" + s + "'");
  return std::chrono::microseconds(static_cast<long long>(std::llround(us)));
}

std::string matrix_key_channel(std::string_view matrix, std::size_t row, std::size_t column) {
  return std::string(matrix) + "." + std::to_string(row) + "." + std::to_string(column);
}

}  // namespace pb::gpio
