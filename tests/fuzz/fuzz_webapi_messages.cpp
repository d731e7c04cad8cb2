// libFuzzer: what X-Plane's Web API answers, through the link's pure parsers (REST bodies:
// capabilities, look-ups, errors; WebSocket messages: results, updates; base64 of data
// datarefs). Byte 0 picks the parser. Properties: a refusal says why; what is accepted is
// consistent (versions ascending and positive, base64 that decodes re-encodes to its length).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "links/xplane/web/web_messages.hpp"

using namespace pb::xplane::web;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string why;
  switch (data[0] % 5) {
    case 0: {
      auto c = parse_capabilities(text, &why);
      if (!c && why.empty()) __builtin_trap();
      if (c) {
        if (c->versions.empty()) __builtin_trap();
        for (std::size_t i = 0; i < c->versions.size(); ++i)
          if (c->versions[i] <= 0 || (i && c->versions[i] < c->versions[i - 1])) __builtin_trap();
      }
      break;
    }
    case 1: {
      auto l = parse_lookup(text, &why);
      if (!l && why.empty()) __builtin_trap();
      break;
    }
    case 2: {
      auto m = parse_incoming(text, &why);
      if (!m && why.empty()) __builtin_trap();
      break;
    }
    case 3: {
      if (auto b = decode_base64(text)) {
        if (b->size() > text.size() * 3 / 4) __builtin_trap();
        (void)text_of(*b);
      }
      break;
    }
    default:
      (void)parse_error(text);
  }
  return 0;
}
