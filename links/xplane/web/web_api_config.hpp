#pragma once
// `sim: { xplane: { web: { url: "http://HOST:PORT" } } }`: where X-Plane's local Web API is.
// Pure (no I/O): the X-Plane section's reader and the link share it.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace pb::xplane::web {

struct WebApiConfig {
  std::string host = "127.0.0.1";
  std::uint16_t port = 8086;
  bool operator==(const WebApiConfig&) const = default;
  std::string url() const { return "http://" + host + ":" + std::to_string(port); }
};

// "http://HOST[:PORT]" (8086 by default; no path, no https: X-Plane serves plain HTTP on its
// loopback); nullopt with *why saying what to write.
std::optional<WebApiConfig> parse_web_url(std::string_view url, std::string* why);
// X-Plane answers its Web API on its own loopback only: any other host is a forwarded port.
bool is_loopback_host(const std::string& host);
// The sentence the daemon logs when the URL is not loopback: how such a port is forwarded.
std::string forwarded_port_notice(const WebApiConfig& config);

}  // namespace pb::xplane::web
