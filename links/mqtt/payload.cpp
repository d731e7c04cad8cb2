#include "links/mqtt/payload.hpp"

#include <charconv>
#include <cmath>

namespace pb::mqtt {

const char* to_string(Refusal r) {
  switch (r) {
    case Refusal::none:
      return "accepted";
    case Refusal::oversized:
      return "too big";
    case Refusal::malformed:
      return "not a value";
  }
  return "?";
}

std::string number_payload(double v) {
  char buf[32];  // the shortest round-trip form of a double needs at most 24
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc()) return {};
  return std::string(buf, end);
}

Refusal parse_number_payload(std::string_view payload, double* out) {
  if (payload.size() > kMaxNumberPayload) return Refusal::oversized;
  if (payload.empty()) return Refusal::malformed;
  const char* first = payload.data();
  const char* last = first + payload.size();
  double v = 0;
  // from_chars takes no leading '+' or space and no hex without "p" (chars_format::general), and
  // reads "inf" and "nan": those are refused below, as is every byte it did not use.
  const auto [end, ec] = std::from_chars(first, last, v, std::chars_format::general);
  if (ec != std::errc() || end != last || !std::isfinite(v)) return Refusal::malformed;
  *out = v;
  return Refusal::none;
}

Refusal check_text_payload(std::string_view payload) {
  if (payload.size() > kMaxTextPayload) return Refusal::oversized;
  return valid_utf8(payload) ? Refusal::none : Refusal::malformed;
}

std::optional<bool> parse_status_payload(std::string_view payload) {
  if (payload == kOnline) return true;
  if (payload == kOffline) return false;
  return std::nullopt;
}

bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;
    std::uint32_t cp = 0, min = 0;
    if ((c & 0xE0) == 0xC0) {
      n = 1, cp = c & 0x1F, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2, cp = c & 0x0F, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3, cp = c & 0x07, min = 0x10000;
    } else {
      return false;  // a continuation byte first, or 0xF8..0xFF
    }
    if (s.size() - i <= n) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n + 1;
  }
  return true;
}

}  // namespace pb::mqtt
