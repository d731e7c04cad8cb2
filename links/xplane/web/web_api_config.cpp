#include "links/xplane/web/web_api_config.hpp"

namespace pb::xplane::web {

std::optional<WebApiConfig> parse_web_url(std::string_view url, std::string* why) {
  auto fail = [&](const std::string& w) {
    if (why) *why = "'" + std::string(url) + "': " + w + " (expected http://HOST:PORT, e.g. http://127.0.0.1:8086)";
    return std::nullopt;
  };
  constexpr std::string_view scheme = "http://";
  if (url.substr(0, scheme.size()) != scheme) return fail("X-Plane serves its Web API over plain http://");
  std::string_view rest = url.substr(scheme.size());
  while (!rest.empty() && rest.back() == '/') rest.remove_suffix(1);
  if (rest.find('/') != std::string_view::npos) return fail("no path after the port (the link adds /api/...)");
  WebApiConfig c;
  const auto colon = rest.rfind(':');
  std::string_view host = rest.substr(0, colon);
  if (colon != std::string_view::npos) {
    unsigned port = 0;
    const auto p = rest.substr(colon + 1);
    if (p.empty() || p.size() > 5 || p.find_first_not_of("0123456789") != std::string_view::npos ||
        (port = static_cast<unsigned>(std::stoul(std::string(p)))) == 0 || port > 65535)
      return fail("the port is a number from 1 to 65535");
    c.port = static_cast<std::uint16_t>(port);
  }
  if (host.empty()) return fail("no host");
  c.host = std::string(host);
  return c;
}

bool is_loopback_host(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::string forwarded_port_notice(const WebApiConfig& c) {
  return "X-Plane Web API at " + c.url() +
         ": X-Plane serves it on its own loopback only (127.0.0.1:8086), so this must be a forwarded port. "
         "On the panel machine: ssh -N -L " + std::to_string(c.port) + ":127.0.0.1:8086 USER@SIM-PC (then url: "
         "http://127.0.0.1:" + std::to_string(c.port) + "), or on the sim PC: socat TCP-LISTEN:" +
         std::to_string(c.port) + ",fork,reuseaddr TCP:127.0.0.1:8086 (see README, 'Held commands, text and aircraft')";
}

}  // namespace pb::xplane::web
