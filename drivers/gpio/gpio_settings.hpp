#pragma once
// The typed settings of one `driver: gpio` device entry in the panel YAML:
//
//   devices:
//     pi:
//       driver: gpio
//       chip: gpiochip0            # name, /dev path, number, or label (required)
//       debounce: 5ms              # default for inputs and matrix keys (default 5ms; 0 = off)
//       consumer: panelbridge      # the consumer name the kernel shows for our lines
//       reconnect_ms: [250, 5000]  # first and longest reopen delay while the chip is missing
//       inputs:                    # channel: { line, bias, active_low, debounce }  or  channel: LINE
//         gear:  { line: 17, bias: pull-up, active_low: true }
//         enc.a: { line: GPIO22, bias: pull-up, debounce: 0 }
//       matrix:                    # channels NAME.ROW.COLUMN
//         keys: { rows: [5, 6, 7], columns: [12, 13, 16], scan_hz: 200, active_low: true,
//                 bias: pull-up, debounce: 10ms, idle_rows: released }
//       outputs:                   # channel: { line, active_low, open_drain }  or  channel: LINE
//         gear_lamp: { line: 24, active_low: false }
//
// bias: as-is (default), disable, pull-up, pull-down. A matrix's `bias` is its columns' (default
// pull-up when active_low, else pull-down). idle_rows: released (default; the rows not being
// scanned are high impedance: open-drain when active_low, open-source otherwise) or driven
// (push-pull, idle rows driven inactive: only with a diode per key, else two keys pressed in
// one column short a driven row to an idle one). Channel names are unique across the device and a
// line text appears once; both are FILE:LINE:COL errors naming the other use.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/gpio/line_spec.hpp"
#include "config/reconnect_setting.hpp"

namespace pb::config {
class MapReader;
struct KeyTable;
}

namespace pb::gpio {

enum class Bias : std::uint8_t { as_is, disable, pull_up, pull_down };
const char* to_string(Bias b);

struct InputSettings {
  std::string channel;
  LineRef line;
  Bias bias = Bias::as_is;
  bool active_low = false;
  std::chrono::microseconds debounce{0};
};

enum class IdleRows : std::uint8_t { released, driven };

struct MatrixSettings {
  std::string name;
  std::vector<LineRef> rows, columns;
  double scan_hz = 100;  // full scans per second
  bool active_low = true;
  Bias bias = Bias::pull_up;  // of the columns
  IdleRows idle_rows = IdleRows::released;
  std::chrono::microseconds debounce{0};
};

struct OutputSettings {
  std::string channel;
  LineRef line;
  bool active_low = false;
  bool open_drain = false;
};

struct GpioSettings {
  std::string chip;
  std::chrono::microseconds debounce{5000};
  std::string consumer = "panelbridge";
  config::Reconnect reconnect{std::chrono::milliseconds(250), std::chrono::milliseconds(5000)};
  std::vector<InputSettings> inputs;
  std::vector<MatrixSettings> matrices;
  std::vector<OutputSettings> outputs;
};

// Reads the device's mapping (driver: gpio already chosen).
// The keys of a `driver: gpio` device (config/section_keys.hpp).
const config::KeyTable& gpio_keys();
std::optional<GpioSettings> parse_gpio_settings(config::MapReader& device);

}  // namespace pb::gpio
