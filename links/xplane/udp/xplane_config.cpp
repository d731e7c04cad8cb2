#include "links/xplane/udp/xplane_config.hpp"

#include <cctype>
#include <filesystem>

#include "config/panel_config.hpp"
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

const config::KeyTable& web_keys() {
  static const config::KeyTable t{
      .id = "xplane_web",
      .doc = "X-Plane's local Web API (12.1.1+): held commands, text datarefs, the aircraft that is loaded",
      .keys = {{.name = "url", .type = config::KeyType::string,
                .doc = "http://HOST:PORT of X-Plane's Web API (X-Plane serves it on its loopback, port 8086; "
                       "another machine reaches it through a forwarded port)",
                .required = true}}};
  return t;
}

std::optional<web::WebApiConfig> parse_web_section(config::MapReader& r) {
  if (!r.valid()) return std::nullopt;
  std::optional<web::WebApiConfig> c;
  if (auto url = r.string("url", config::Need::required)) {
    std::string why;
    c = web::parse_web_url(*url, &why);
    if (!c) r.error("url", why);
  }
  r.finish();
  return c;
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

const config::KeyTable& xplane_keys() {
  using config::KeyType;
  static const config::KeyTable t{
      .id = "xplane",
      .doc = "the X-Plane link (UDP)",
      .keys = {
          {.name = "host", .type = KeyType::string,
           .doc = "auto (the master found by its beacon), an IPv4 address or a host name", .default_text = "auto"},
          {.name = "port", .type = KeyType::integer, .doc = "X-Plane's UDP port (ignored with host: auto)", .min = 1,
           .max = 65535, .default_text = "49000"},
          {.name = "rate_hz", .type = KeyType::number, .doc = "RREF rate asked for, per second", .min = 1, .max = 100,
           .default_text = "30"},
          {.name = "stale_after", .type = KeyType::number,
           .doc = "seconds without data before the outputs that read the sim park", .min = 0.1, .max = 3600,
           .default_text = "2"},
          {.name = "resubscribe_max", .type = KeyType::number,
           .doc = "longest wait between subscription retries while stale, seconds", .min = 0.1, .max = 3600,
           .default_text = "30"},
          {.name = "dref_min_period", .type = KeyType::number,
           .doc = "shortest time between two writes of one dataref, seconds", .min = 0, .max = 10,
           .default_text = "0.05"},
          {.name = "local_port", .type = KeyType::integer, .doc = "our UDP port (0: any free port)", .min = 0,
           .max = 65535, .default_text = "0"},
          {.name = "beacon_group", .type = KeyType::string,
           .doc = "multicast group of the beacon (tests; X-Plane uses 239.255.1.1)", .default_text = "239.255.1.1"},
          {.name = "beacon_port", .type = KeyType::integer, .doc = "the beacon's UDP port (tests)", .min = 1,
           .max = 65535, .default_text = "49707"},
          {.name = "beacon_silence", .type = KeyType::number,
           .doc = "seconds without a beacon before the sim counts as restarted", .min = 0.1, .max = 3600,
           .default_text = "3"},
          {.name = "datarefs", .type = KeyType::string,
           .doc = "X-Plane's DataRefs.txt (Resources/plugins/), relative to the panel file: `check` validates the "
                  "panel's datarefs against it"},
          {.name = "web", .type = KeyType::table,
           .doc = "X-Plane's local Web API beside UDP: held commands (hold: true), text datarefs, the aircraft",
           .sub = &web_keys()},
      }};
  return t;
}

std::optional<XPlaneConfig> parse_xplane_config(config::MapReader& r) {
  r.use_table(xplane_keys());
  if (!r.valid()) return std::nullopt;
  const std::size_t errors_before = r.diags().error_count();
  XPlaneConfig c;
  if (auto v = r.string("host")) {
    if (auto bad = check_host(*v))
      r.error("host", *bad);
    else
      c.host = *v;
  }
  if (auto v = r.integer("port")) c.port = static_cast<std::uint16_t>(*v);
  if (auto v = r.number("rate_hz")) c.rate_hz = *v;
  if (auto v = r.number("stale_after")) c.stale_after = *v;
  if (auto v = r.number("resubscribe_max")) c.resubscribe_max = *v;
  if (auto v = r.number("dref_min_period")) c.dref_min_period = *v;
  if (auto v = r.integer("local_port")) c.local_port = static_cast<std::uint16_t>(*v);
  if (auto v = r.string("datarefs")) {
    std::filesystem::path p(*v);
    if (p.is_relative()) p = std::filesystem::path(r.file()).parent_path() / p;
    c.datarefs = p.string();
  }
  if (auto v = r.string("beacon_group")) {
    if (!is_ipv4(*v) || std::stoi(v->substr(0, v->find('.'))) < 224 || std::stoi(v->substr(0, v->find('.'))) > 239)
      r.error("beacon_group", "'" + *v + "' is not an IPv4 multicast group; expected 224.0.0.0..239.255.255.255 (X-Plane uses 239.255.1.1)");
    else
      c.beacon_group = *v;
  }
  if (auto v = r.integer("beacon_port")) c.beacon_port = static_cast<std::uint16_t>(*v);
  if (auto v = r.number("beacon_silence")) c.beacon_silence = *v;
  if (r.has("web")) {
    auto w = r.map("web");
    c.web = parse_web_section(w);
  }
  r.finish();
  if (r.diags().error_count() != errors_before) return std::nullopt;
  return c;
}

std::optional<XPlaneConfig> read_xplane_section(const config::PanelConfig& panel, Diagnostics& diags, bool* invalid) {
  return config::read_optional_section(panel.xplane, panel.file, diags, "sim.xplane", xplane_keys(),
                                       parse_xplane_config, invalid);
}

}  // namespace pb::xplane
