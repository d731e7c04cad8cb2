#include "drivers/hid/hid_settings.hpp"

#include <cstdio>

#include "config/reconnect_setting.hpp"
#include "config/yaml_reader.hpp"

namespace pb::hid {

std::string describe(const HidMatch& m) {
  std::string s;
  char b[16];
  auto add = [&](const std::string& part) { s += (s.empty() ? "" : " ") + part; };
  if (m.vid) std::snprintf(b, sizeof b, "0x%04x", *m.vid), add(std::string("vid ") + b);
  if (m.pid) std::snprintf(b, sizeof b, "0x%04x", *m.pid), add(std::string("pid ") + b);
  if (m.serial) add("serial \"" + *m.serial + "\"");
  if (m.usage_page) std::snprintf(b, sizeof b, "0x%04x", *m.usage_page), add(std::string("usage_page ") + b);
  if (m.usage) std::snprintf(b, sizeof b, "0x%04x", *m.usage), add(std::string("usage ") + b);
  if (m.interface) add("interface " + std::to_string(*m.interface));
  if (m.path) add("path " + *m.path);
  return s.empty() ? "(any)" : s;
}

std::optional<HidSettings> parse_hid_settings(config::MapReader& r) {
  using config::Need;
  std::size_t errors_before = r.diags().error_count();
  HidSettings s;
  r.allow({"driver"});
  // map() on an absent key is avoided: it is reported here instead (see the report's note on
  // MapReader and absent sections).
  if (!r.has("match")) r.node("match", Need::required);
  if (r.has("match")) {
    config::MapReader m = r.map("match", Need::required);
    auto u16 = [&](const char* key) -> std::optional<std::uint16_t> {
      auto v = m.integer(key, Need::optional, 0, 0xffff);
      return v ? std::optional<std::uint16_t>(std::uint16_t(*v)) : std::nullopt;
    };
    s.match.vid = u16("vid");
    s.match.pid = u16("pid");
    s.match.serial = m.string("serial");
    s.match.usage_page = u16("usage_page");
    s.match.usage = u16("usage");
    if (auto i = m.integer("interface", Need::optional, 0, 255)) s.match.interface = int(*i);
    s.match.path = m.string("path");
    if (s.match.path && s.match.path->rfind("/dev/hidraw", 0) != 0)
      m.error("path", "expected a hidraw node such as /dev/hidraw0, got \"" + *s.match.path + "\"");
    if (s.match.pid && !s.match.vid && m.has("pid"))
      m.error("pid", "pid needs vid as well (product ids are only unique per vendor)");
    if (!m.has("vid") && !m.has("path"))
      r.error("match", "match needs vid (with pid, serial, usage_page, usage or interface to narrow it) or path");
    m.finish();
    if (!m.valid()) return std::nullopt;
  }
  config::read_reconnect_ms(r, s.reconnect_initial, s.reconnect_max);
  r.finish();
  if (r.diags().error_count() != errors_before) return std::nullopt;
  return s;
}

}  // namespace pb::hid
