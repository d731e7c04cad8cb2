#pragma once
// A Pololu Maestro servo controller: over its serial command port (`port:`) or native USB.
//
// Channels:
//   servo.N      output: pulse width in microseconds (target = us x 4 quarter-us, 0..4095.75);
//                0 stops the pulses (the Maestro's "off"), as does release().
//   position.N   input: the position the Maestro reports (us), polled every `poll`.
//   errors       input: the error register (bits, see protocol.hpp error_names()), polled too.
// States:
//   offline   the port or USB device is missing or vanished (the reason names it): reopened
//             with backoff; targets are kept (latest per channel) and sent when it is back;
//   online    open, and the last poll read no errors;
//   degraded  the last poll read errors (the reason names them), or got no answer in time.
// On every (re)open the configured speeds and accelerations are written first, then every target
// written so far (the latest only: writes made while the device was away are kept, not queued).
// Writes are coalesced: the latest target per channel wins, and flush() (the daemon calls it
// once per loop turn) sends the change set together. On a Mini Maestro (`model: mini12`,
// `mini18`, `mini24`) over the serial port that is one Set Multiple Targets (0x9F) per run of
// consecutive channels with known targets (unchanged ones in the run are sent their own target
// again); on a Micro Maestro, or with no `model:` (it may be a Micro, which has no 0x9F), one
// Set Target per changed channel, all in one write() on the port; on native USB one SET_TARGET
// control transfer each (the USB interface has no multi-target request). release() is sent
// from a flush the driver posts (the daemon does not flush after a release).
#include <functional>
#include <memory>
#include <string>

#include "drivers/common/pimpl_driver.hpp"
#include "drivers/maestro/link.hpp"
#include "drivers/maestro/maestro_settings.hpp"

namespace boost::asio {
class io_context;
}

namespace pb::maestro {

// Makes the device's link once the loop is known. Injectable for tests.
using LinkFactory = std::function<std::unique_ptr<Link>(boost::asio::io_context& loop, const MaestroSettings& s)>;

// The driver's state, shared with the loop handlers it posts (maestro_driver.cpp).
struct MaestroDriverImpl;

class MaestroDriver final : public drivers::PimplDriver<MaestroDriverImpl> {
 public:
  MaestroDriver(std::string name, MaestroSettings settings, LinkFactory factory = {});
};

// The link the settings ask for: SerialLink on `port`, else UsbLink.
std::unique_ptr<Link> make_link(boost::asio::io_context& loop, const MaestroSettings& s);

std::unique_ptr<drivers::Driver> make_maestro_driver(std::string name, const MaestroSettings& settings);

}  // namespace pb::maestro
