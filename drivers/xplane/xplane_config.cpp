#include "drivers/xplane/xplane_config.hpp"

#include <cctype>

#include "config/yaml_reader.hpp"

namespace pb::xplane {
namespace {

bool is_ipv4(const std::string& s) {
  int parts = 0;
  std::size_t i = 0;
  while (i <= s.size()) {
    std::size_t j = i;
    while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
    if (j == i || j - i > 3 || std::stoi(s.substr(i, j - i)) > 255) return false;
    ++parts;
    if (j == s.size()) break;
    if (s[j] != '.') return false;
    i = j + 1;
  }
  return parts == 4;
}

bool looks_numeric(const std::string& s) {
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.') return false;
  return true;
}

bool is_hostname(const std::string& s) {
  if (s.empty() || s.size() > 253) return false;
  std::size_t label = 0;
  char prev = '.';
  for (char c : s) {
    if (c == '.') {
      if (label == 0 || prev == '-') return false;
      label = 0;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '-') {
      if (label == 0 && c == '-') return false;
      if (++label > 63) return false;
    } else {
      return false;
    }
    prev = c;
  }
  return label > 0 && prev != '-';
}

}  // namespace

std::optional<std::string> check_host(const std::string& host) {
  if (host == "auto") return std::nullopt;
  if (looks_numeric(host)) {
    if (is_ipv4(host)) return std::nullopt;
    return "'" + host + "' is not an IPv4 address; expected four numbers 0..255 such as 192.168.1.20";
  }
  if (is_hostname(host)) return std::nullopt;
  return "'" + host + "' is not a host name; expected 'auto', an IPv4 address or a name such as xplane-pc.local";
}

std::optional<XPlaneConfig> parse_xplane_config(config::MapReader& r) {
  if (!r.valid()) return std::nullopt;
  const std::size_t errors_before = r.diags().error_count();
  XPlaneConfig c;
  if (auto v = r.string("host")) {
    if (auto bad = check_host(*v))
      r.error("host", *bad);
    else
      c.host = *v;
  }
  if (auto v = r.integer("port", config::Need::optional, 1, 65535)) c.port = static_cast<std::uint16_t>(*v);
  if (auto v = r.number("rate_hz", config::Need::optional, 1, 100)) c.rate_hz = *v;
  if (auto v = r.number("stale_after", config::Need::optional, 0.1, 3600)) c.stale_after = *v;
  if (auto v = r.number("resubscribe_max", config::Need::optional, 0.1, 3600)) c.resubscribe_max = *v;
  if (auto v = r.number("dref_min_period", config::Need::optional, 0, 10)) c.dref_min_period = *v;
  if (auto v = r.integer("local_port", config::Need::optional, 0, 65535)) c.local_port = static_cast<std::uint16_t>(*v);
  if (auto v = r.string("beacon_group")) {
    if (!is_ipv4(*v) || std::stoi(v->substr(0, v->find('.'))) < 224 || std::stoi(v->substr(0, v->find('.'))) > 239)
      r.error("beacon_group", "'" + *v + "' is not an IPv4 multicast group; expected 224.0.0.0..239.255.255.255 (X-Plane uses 239.255.1.1)");
    else
      c.beacon_group = *v;
  }
  if (auto v = r.integer("beacon_port", config::Need::optional, 1, 65535)) c.beacon_port = static_cast<std::uint16_t>(*v);
  if (auto v = r.number("beacon_silence", config::Need::optional, 0.1, 3600)) c.beacon_silence = *v;
  r.finish();
  if (r.diags().error_count() != errors_before) return std::nullopt;
  return c;
}

}  // namespace pb::xplane
