// `web:` of the panel file: where the console listens, its token file, read-only.
#include <arpa/inet.h>

#include <charconv>

#include "config/panel_keys.hpp"
#include "config/panel_sections.hpp"

namespace pb::config {

std::optional<std::pair<std::string, std::uint16_t>> parse_listen(std::string_view text, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = "'" + std::string(text) + "': " + why + " (expected [ADDR:]PORT, e.g. 8088, 0.0.0.0:8088 or [::1]:8088)";
    return std::nullopt;
  };
  std::string host = "127.0.0.1";
  std::string_view port_text = text;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string_view::npos || close + 1 >= text.size() || text[close + 1] != ':')
      return fail("an IPv6 address in brackets is followed by :PORT");
    host = std::string(text.substr(1, close - 1));
    port_text = text.substr(close + 2);
    in6_addr a6{};
    if (inet_pton(AF_INET6, host.c_str(), &a6) != 1) return fail("'" + host + "' is not an IPv6 address");
  } else if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    host = std::string(text.substr(0, colon));
    port_text = text.substr(colon + 1);
    in_addr a4{};
    if (inet_pton(AF_INET, host.c_str(), &a4) != 1)
      return fail("'" + host + "' is not an IPv4 address (host names are not resolved: give the address)");
  }
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (ec != std::errc{} || end != port_text.data() + port_text.size() || port > 65535)
    return fail("the port is a number from 0 to 65535");
  return std::pair{host, static_cast<std::uint16_t>(port)};
}

const KeyTable& web_keys() {
  static const KeyTable t{
      .id = "web",
      .doc = "the web console (panelbridge run --web): live view, learn, calibration, output test mode; off without "
             "this section",
      .keys = {
          {.name = "listen", .type = KeyType::custom,
           .doc = "[ADDR:]PORT; an address other than loopback needs the token", .default_text = "127.0.0.1:8088",
           .schema = R"j({"type": ["string", "integer"]})j"},
          {.name = "token_file", .type = KeyType::string,
           .doc = "the console's token (generated at first start, mode 0600); default: the service's state directory"},
          {.name = "read_only", .type = KeyType::boolean, .doc = "look, never change: no test mode, no save",
           .default_text = "false"},
          {.name = "test_idle", .type = KeyType::number,
           .doc = "seconds an output stays in the test mode while its page sends nothing, then returns to its live "
                  "value by its slew",
           .min = 1, .max = 3600, .default_text = "60"},
      },
      .short_form = R"j({"type": "null"})j"};
  return t;
}

void read_web(MapReader& top, PanelConfig& cfg) {
  if (!top.has("web")) return;  // absent, or `web:` with nothing: no console
  WebSpec spec;
  spec.pos = top.where("web");
  auto web = top.map("web");
  if (!web.valid()) return;
  if (auto listen = web.string("listen")) {
    std::string why;
    if (auto hp = parse_listen(*listen, &why)) std::tie(spec.host, spec.port) = *hp;
    else web.error("listen", why);
  }
  spec.token_file = web.string("token_file");
  if (auto ro = web.boolean("read_only")) spec.read_only = *ro;
  if (auto idle = web.number("test_idle")) spec.test_idle = *idle;
  web.finish();
  cfg.web = spec;
}

}  // namespace pb::config
