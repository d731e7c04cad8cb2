#pragma once
// The typed settings of one `driver: pca9685` device entry in the panel YAML:
//
//   devices:
//     servos:
//       driver: pca9685
//       bus: /dev/i2c-1            # the i2c-dev node, or its number (1 = /dev/i2c-1); required
//       address: 0x40              # 7-bit address, 0x40..0x7F (A0..A5 pins); default 0x40
//       frequency: 50              # PWM frequency in Hz; default 50 (analog servos)
//       oscillator: 25000000       # Hz; default 25 MHz; calibrate per board (27 MHz is common)
//       output_drive: totem_pole   # MODE2 OUTDRV: totem_pole (default) | open_drain
//       invert: false              # MODE2 INVRT: inverted outputs (an inverting buffer)
//       outputs: [servo.0, servo.1]    # or [servo.0..servo.15]; default all sixteen
//       on_stop: hold              # after the park values: hold (keep pulsing, default) | release
//       reconnect_ms: [250, 5000]  # first and longest reopen delay while the chip is missing
//
// A frequency whose prescale round(osc / (4096 f)) - 1 falls outside 3..255 is an error that
// names the valid frequencies at that oscillator.
#include <chrono>
#include <optional>
#include <string>
#include <vector>
#include "config/reconnect_setting.hpp"

namespace pb::config {
class MapReader;
struct KeyTable;
}

namespace pb::i2c {

enum class StopAction { hold, release };

struct Pca9685Settings {
  std::string bus;                  // "/dev/i2c-1"
  unsigned address = 0x40;
  double frequency_hz = 50;
  double oscillator_hz = 25e6;
  unsigned prescale = 121;          // from frequency and oscillator
  bool totem_pole = true;
  bool invert = false;
  std::vector<unsigned> outputs;    // channel numbers, increasing, no repeats
  StopAction on_stop = StopAction::hold;
  config::Reconnect reconnect{std::chrono::milliseconds(250), std::chrono::milliseconds(5000)};
};

std::string servo_channel_name(unsigned channel);  // "servo.3"

// Reads the device's mapping (driver: pca9685 already chosen).
// The keys of a `driver: pca9685` device (config/section_keys.hpp).
const config::KeyTable& pca9685_keys();
std::optional<Pca9685Settings> parse_pca9685_settings(config::MapReader& device);

}  // namespace pb::i2c
