#pragma once
// A SocketCAN interface in the Asio loop: DBC-style signals and CANaerospace messages as channels.
//
// Channels: each signal's `name` (its direction as declared), and `canaerospace.<name>` for the
// profile's named normal-operation ids (cas::named_ids()) when `canaerospace:` is set.
// Outputs: write() keeps the latest value per signal; flush() (once per loop turn, by the
// daemon) sends one frame per frame id (per multiplexer page) whose bytes changed, and only
// once every bound output signal of that frame (of that page) has a value: a frame never goes
// out with a signal nobody has written yet (a park value counts as written). Signals of the
// frame that no output binds travel as raw 0 (every bit clear: physical value = `offset`).
// CANaerospace outputs are one message per id, sent the same way. `period` re-sends complete
// frames only.
// States:
//   offline   the interface is missing or down, or the socket failed: reopened with backoff;
//             output values are kept (latest per signal) and sent when it is back (every
//             complete frame, once, with its latest values);
//   online    the socket is open and the controller is error-active;
//   degraded  an error frame said bus-off, error-passive or warning; back to online when the
//             controller reports restart or error-active again.
// Inputs are delivered when their value changes, and always the first time after start, a
// reopen or a timeout. Frames of a bound id with the wrong length, malformed CANaerospace
// messages and remote frames are counted in `dropped`. An input with a timeout that sees no
// frame for that long gets on_stale once.
#include <functional>
#include <memory>
#include <string>

#include "drivers/can/can_settings.hpp"
#include "drivers/can/can_socket.hpp"
#include "drivers/common/pimpl_driver.hpp"

namespace pb::can {

// Opens the device's socket: the filters are those of the bound inputs. Returns -1 and sets
// `why` on failure. Injectable so tests can hand in one end of a socketpair(SOCK_SEQPACKET).
using SocketOpener = std::function<int(const std::vector<KernelFilter>& filters, std::string& why)>;

// The driver's state, shared with the loop handlers it posts (can_driver.cpp).
struct CanDriverImpl;

class CanDriver final : public drivers::PimplDriver<CanDriverImpl> {
 public:
  CanDriver(std::string name, CanSettings settings, SocketOpener opener = {});
};

std::unique_ptr<drivers::Driver> make_can_driver(std::string name, const CanSettings& settings);

}  // namespace pb::can
