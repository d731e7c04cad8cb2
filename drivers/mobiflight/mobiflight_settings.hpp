#pragma once
// The typed settings of one `driver: mobiflight` device entry in the panel YAML:
//
//   devices:
//     mega:
//       driver: mobiflight
//       port: /dev/serial/by-id/usb-Arduino__www.arduino.cc__0042_85734323430351F0B1E1-if00
//       match: { serial: SN-CB1-568 }   # instead of port: the board's MobiFlight serial, found
//                                       #   among the /dev/serial/by-id ports
//       board:                          # optional: the board's devices, uploaded and saved when
//         - { button: Btn1, pin: 22 }   #   they differ from what the board holds (without it the
//         - ...                         #   board's own config is used as it is)
//       reconnect_ms: [500, 10000]      # first and longest reopen delay while it is missing
//
// `board:` entries, one kind key naming the device, then its wiring (pins are numbers or
// A0..A15; every key beyond the first two columns is optional):
//   { button: N, pin }
//   { encoder: N, pins: [a, b], type: 0..4 }                      (detents per cycle, as MobiFlight)
//   { analog: N, pin, sensitivity: 0..255, pullup: false }
//   { output: N, pin }
//   { servo: N, pin }
//   { stepper: N, pins: [1, 2, 3, 4] | [step, dir], home: PIN, mode: full|half|driver,
//     backlash: 0..127, idle_off: false, speed: STEPS/S, accel: STEPS/S2 }
//   { segment: N, pins: { data, clk, cs }, digits: 1..8, brightness: 0..15, modules: 1..8,
//     chip: max7219|tm1637 }
//   { lcd: N, address: 0x27, columns, lines }
//   { outputshifter: N, pins: { latch, clock, data }, modules: 1..8 }
//   { inputshifter: N, pins: { latch, clock, data }, modules: 1..8 }
//   { diginmux: N, pins: { data, select: [s0, s1, s2, s3] }, channels: 8|16 }
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"
#include "drivers/mobiflight/board_config.hpp"
#include "config/reconnect_setting.hpp"

namespace pb::config {
class MapReader;
struct KeyTable;
}

namespace pb::mobiflight {

// A config field: a number, or analog pin An (its number depends on the board type).
struct EntryField {
  int number = 0;
  int analog = -1;  // >= 0: An
  bool operator==(const EntryField&) const = default;
};

struct BoardEntry {
  int type = 0;                     // the firmware's device type id
  std::vector<EntryField> fields;   // the config fields, in the config's order
  std::string name;
  SourcePos pos;
  int digits = 0;                   // segment: digits per module shown (0: the chip's all)
  int modules = 1;                  // segment: modules on the chain
  std::optional<int> speed, accel;  // stepper: sent with kSetStepperSpeedAccel after activation
};

struct MobiFlightSettings {
  std::optional<std::string> port;
  std::optional<std::string> match_serial;
  std::optional<std::vector<BoardEntry>> board;
  config::Reconnect reconnect{std::chrono::milliseconds(500), std::chrono::milliseconds(10000)};

  // Not panel-file keys: the handshake's timing (tests shorten them) and where `match:` looks.
  std::chrono::milliseconds boot_wait{3000};      // after opening: the board's boot message
  std::chrono::milliseconds reply_timeout{2000};  // an answer to a request
  std::chrono::milliseconds keepalive{5000};      // kGetInfo while idle (and no power saving)
  std::string by_id_dir = "/dev/serial/by-id";
};

// Reads the device's mapping (driver: mobiflight already chosen).
// The keys of a `driver: mobiflight` device (config/section_keys.hpp).
const config::KeyTable& mobiflight_keys();
std::optional<MobiFlightSettings> parse_mobiflight_settings(config::MapReader& device);

// The config the entries describe on a board of `board_type` (An resolved); nullopt and *why
// (naming the entry) when a pin cannot be placed on that board or the text would not fit.
std::optional<BoardConfig> desired_config(const std::vector<BoardEntry>& entries, std::string_view board_type,
                                          std::string* why);

}  // namespace pb::mobiflight
