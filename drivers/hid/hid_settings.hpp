#pragma once
// The typed settings of one HID device entry in the panel YAML:
//
//   devices:
//     quadrant:
//       driver: hid
//       match:                 # every key given must match; at least vid or path
//         vid: 0x068e          # USB vendor id in hex, as lsusb prints it (or "068e")
//         pid: 0x00f2          # product id (needs vid); a bare 2341 is an error (decimal)
//         serial: "A1B2"       # USB serial string, exact
//         usage_page: 0x01     # top-level collection usage page (0x01 Generic Desktop)
//         usage: 0x04          # top-level usage (0x04 joystick, 0x05 gamepad)
//         interface: 0         # USB interface number
//         path: /dev/hidraw3   # one node (unstable across replugs: prefer ids)
//       reconnect_ms: [250, 5000]   # first and longest retry delay while offline
//       read_every_ms: 8            # a streaming device read at most every 8 ms (the default; 0: each report at once)
//
// When several devices match, the first by hidraw path is used.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include "config/reconnect_setting.hpp"

namespace pb::config {
class MapReader;
struct KeyTable;
}

namespace pb::hid {

struct HidMatch {
  std::optional<std::uint16_t> vid, pid;
  std::optional<std::string> serial;
  std::optional<std::uint16_t> usage_page, usage;
  std::optional<int> interface;
  std::optional<std::string> path;
};

// "vid 0x068e pid 0x00f2 serial A1B2", for messages.
std::string describe(const HidMatch& m);

struct HidSettings {
  HidMatch match;
  config::Reconnect reconnect{std::chrono::milliseconds(250), std::chrono::milliseconds(5000)};
  std::chrono::milliseconds read_every{0};  // 0: each report as it comes (the YAML default: config::kReadEveryDefault)
};

// The keys of a `driver: hid` device (config/section_keys.hpp).
const config::KeyTable& hid_keys();

// Reads the device entry (the `driver` key is accepted and left to the caller). Reports every
// problem to the reader's diagnostics at its FILE:LINE:COL and calls finish(), so unknown keys
// are errors; nullopt when anything was wrong.
std::optional<HidSettings> parse_hid_settings(config::MapReader& r);

}  // namespace pb::hid
