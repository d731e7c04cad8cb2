#include "drivers/hid/hid_settings.hpp"

#include <cstdio>

#include "config/read_every_setting.hpp"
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

namespace {

using config::KeyType;

// lsusb prints "ID 2341:8037"; `devices` prints the match: to paste. HID usages are hex in the
// HID Usage Tables (0x01 Generic Desktop, 0x04 joystick).
constexpr std::string_view kHex16 = R"j({"allOf": [{"$ref": "#/definitions/hex_id"}], "maximum": 65535})j";

const config::KeyTable& match_keys() {
  static const config::KeyTable t{
      .id = "hid_match",
      .doc = "which HID device: every key given must match; at least vid or path",
      .keys = {
          {.name = "vid", .type = KeyType::custom, .doc = "USB vendor id in hex as lsusb prints it: 0x2341 or \"2341\"",
           .max = 0xffff, .schema = kHex16},
          {.name = "pid", .type = KeyType::custom, .doc = "USB product id in hex (needs vid): 0x8037 or \"8037\"",
           .max = 0xffff, .schema = kHex16},
          {.name = "serial", .type = KeyType::string, .doc = "the USB serial string, exact"},
          {.name = "usage_page", .type = KeyType::custom,
           .doc = "top-level collection usage page in hex (0x01 Generic Desktop)", .max = 0xffff, .schema = kHex16},
          {.name = "usage", .type = KeyType::custom, .doc = "top-level usage in hex (0x04 joystick, 0x05 gamepad)",
           .max = 0xffff, .schema = kHex16},
          {.name = "interface", .type = KeyType::integer, .doc = "USB interface number", .min = 0, .max = 255},
          {.name = "path", .type = KeyType::custom, .doc = "one hidraw node (changes across replugs: prefer ids)",
           .schema = R"j({"type": "string", "pattern": "^/dev/hidraw"})j"},
      },
      .extra_schema = R"j({"anyOf": [{"required": ["vid"]}, {"required": ["path"]}]})j"};
  return t;
}

}  // namespace

const config::KeyTable& hid_keys() {
  static const config::KeyTable t{
      .id = "hid_device",
      .family = "hid",
      .doc = "a USB HID device (joystick, throttle, switch panel) through Linux hidraw",
      .keys = {
          {.name = "match", .type = KeyType::table, .doc = "which device: { vid, pid, serial, usage_page, usage, interface, path }",
           .required = true, .sub = &match_keys()},
          config::reconnect_key(),
          config::reconnect_ms_key(),
          config::kReadEveryKey,
      }};
  return t;
}

std::optional<HidSettings> parse_hid_settings(config::MapReader& r) {
  using config::Need;
  r.use_table(hid_keys());
  std::size_t errors_before = r.diags().error_count();
  HidSettings s;
  // map() on an absent key is avoided: it is reported here instead (see the report's note on
  // MapReader and absent sections).
  if (!r.has("match")) r.node("match");
  if (r.has("match")) {
    config::MapReader m = r.map("match");
    auto u16 = [&](const char* key) -> std::optional<std::uint16_t> {
      auto v = m.hex_id(key, std::string_view(key) == "vid" || std::string_view(key) == "pid"
                                 ? "as lsusb prints them"
                                 : "as the HID usage tables list them");
      return v ? std::optional<std::uint16_t>(std::uint16_t(*v)) : std::nullopt;
    };
    s.match.vid = u16("vid");
    s.match.pid = u16("pid");
    s.match.serial = m.string("serial");
    s.match.usage_page = u16("usage_page");
    s.match.usage = u16("usage");
    if (auto i = m.integer("interface")) s.match.interface = int(*i);
    s.match.path = m.string("path");  // custom: its /dev/hidraw check is here
    if (s.match.path && s.match.path->rfind("/dev/hidraw", 0) != 0)
      m.error("path", "expected a hidraw node such as /dev/hidraw0, got \"" + *s.match.path + "\"");
    if (s.match.pid && !m.has("vid"))  // a vid that is there but bad is reported once, above
      m.error("pid", "pid needs vid as well (product ids are only unique per vendor)");
    if (!m.has("vid") && !m.has("path"))
      r.error("match", "match needs vid (with pid, serial, usage_page, usage or interface to narrow it) or path");
    m.finish();
    if (!m.valid()) return std::nullopt;
  }
  config::read_reconnect(r, s.reconnect);
  s.read_every = config::read_every_ms(r);
  r.finish();
  if (r.diags().error_count() != errors_before) return std::nullopt;
  return s;
}

}  // namespace pb::hid
