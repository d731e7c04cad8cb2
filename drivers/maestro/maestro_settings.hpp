#pragma once
// The typed settings of one `driver: maestro` device entry in the panel YAML:
//
//   devices:
//     maestro:
//       driver: maestro
//       port: /dev/ttyACM0       # the command port (serial protocol); omit: native USB (libusb)
//       serial: "00012345"       # USB only: picks one of several Maestros by serial number
//       device_number: 12        # serial only: Pololu protocol (0xAA, 12, ...) instead of compact
//       model: mini12            # optional: micro6 | mini12 | mini18 | mini24 (channel count;
//                                #   USB: only that product id is opened)
//       channels:                # per-channel settings, written at every (re)start
//         servo.0: { speed: 20, acceleration: 5 }   # Maestro units, 0 = unlimited
//       poll: 100ms              # read positions and errors this often (10ms .. 60s; default 100ms)
//       reconnect_ms: [250, 5000]  # first and longest reopen delay while the device is missing
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "drivers/maestro/usb_requests.hpp"
#include "config/reconnect_setting.hpp"

namespace pb::config {
class MapReader;
struct KeyTable;
}

namespace pb::maestro {

struct ChannelSettings {
  std::optional<std::uint16_t> speed;
  std::optional<std::uint16_t> acceleration;
};

struct MaestroSettings {
  std::optional<std::string> port;            // set: serial transport
  std::optional<std::string> serial;          // USB transport: serial number to match
  std::optional<std::uint8_t> device_number;  // serial transport: Pololu protocol
  const Model* model = nullptr;               // nullptr: any (channels up to 24 are accepted)
  std::map<unsigned, ChannelSettings> channels;
  std::chrono::milliseconds poll{100};
  config::Reconnect reconnect{std::chrono::milliseconds(250), std::chrono::milliseconds(5000)};

  unsigned channel_limit() const { return model ? model->channels : 24; }
};

// "100ms", "0.5s", "2s" -> milliseconds; nullopt if not of that form.
std::optional<std::chrono::milliseconds> parse_duration(std::string_view text);

// Reads the device's mapping (driver: maestro already chosen).
// The keys of a `driver: maestro` device (config/section_keys.hpp).
const config::KeyTable& maestro_keys();
std::optional<MaestroSettings> parse_maestro_settings(config::MapReader& device);

}  // namespace pb::maestro
