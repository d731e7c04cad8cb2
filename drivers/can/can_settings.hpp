#pragma once
// The typed settings of one `driver: can` device entry in the panel YAML:
//
//   devices:
//     pedestal:
//       driver: can
//       interface: vcan0          # SocketCAN network interface (required)
//       fd: false                 # CAN FD frames (payloads up to 64 bytes)
//       reconnect_ms: [250, 5000] # first and longest reopen delay while the interface is down
//       signals:                  # DBC-style signals; one frame = same id, extended, mask
//         - { name: flaps, id: 0x120, start_bit: 0, length: 12, byte_order: intel,
//             signed: false, scale: 0.1, offset: 0, min: 0, max: 40, dlc: 8,
//             direction: input, timeout: 0.5 }
//         - { name: page, id: 0x18FF0010, extended: true, mask: 0x1FFFFF00, start_bit: 0,
//             length: 8, multiplexer: true }
//         - { name: qnh, id: 0x18FF0010, extended: true, mask: 0x1FFFFF00, start_bit: 15,
//             length: 16, byte_order: motorola, mux: 2, direction: output, period: 1 }
//       canaerospace:             # the CANaerospace profile: channels canaerospace.<name>
//         node_id: 10             # this node's id in the messages it sends (0..255)
//         from_node: 3            # accept inputs only from this node (default: any)
//         service_code: 0         # in messages sent
//         timeout: 1.0            # inputs stale after this many seconds without a message
//         period: 0.1             # outputs re-sent at this period (default: on change only)
//
// A signal's bits must lie inside its frame (dlc bytes) and no two signals that can be present
// at once may share a bit: both are FILE:LINE:COL errors naming the signals.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/can/frame_codec.hpp"
#include "config/reconnect_setting.hpp"

namespace pb::config {
class MapReader;
struct KeyTable;
}

namespace pb::can {

enum class SignalDirection : std::uint8_t { input, output };

// What a signal needs besides its bits; parallel to FrameSpec::signals.
struct SignalUse {
  SignalDirection direction = SignalDirection::input;
  std::optional<double> timeout;  // seconds; inputs: stale after this long without the frame
  std::optional<double> period;   // seconds; outputs: re-sent at this period as well
};

struct CanFrameSettings {
  FrameSpec spec;
  std::uint32_t mask = 0;        // received frames match when (rx_id & mask) == (spec.id.id & mask)
  std::vector<SignalUse> uses;   // one per spec.signals entry
};

struct CanAerospaceSettings {
  std::uint8_t node_id = 0;
  std::optional<std::uint8_t> from_node;
  std::uint8_t service_code = 0;
  std::optional<double> timeout;
  std::optional<double> period;
};

struct CanSettings {
  std::string interface;
  bool fd = false;
  config::Reconnect reconnect{std::chrono::milliseconds(250), std::chrono::milliseconds(5000)};
  std::vector<CanFrameSettings> frames;
  std::optional<CanAerospaceSettings> canaerospace;
};

// The frame index and signal index of the signal called `name`, if any.
std::optional<std::pair<std::size_t, std::size_t>> find_signal(const CanSettings& s, std::string_view name);

// The keys of a `driver: can` device (config/section_keys.hpp).
const config::KeyTable& can_keys();
// Reads the device's mapping (driver: can already chosen).
std::optional<CanSettings> parse_can_settings(config::MapReader& device);

}  // namespace pb::can
