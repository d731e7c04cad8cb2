#include "obj8/text_display.hpp"

#include <charconv>

namespace pb::obj8 {

std::string display(std::string_view t) {
  constexpr std::size_t kMax = 40;
  std::string out;
  for (std::size_t i = 0; i < t.size() && i < kMax; ++i) {
    auto c = static_cast<unsigned char>(t[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (t.size() > kMax) out += "...";
  return out;
}

std::string quoted(std::string_view t) {
  std::string out(1, '\'');
  out += display(t);
  out += '\'';
  return out;
}

std::string num(double v) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, p) : std::string("?");
}

}  // namespace pb::obj8
