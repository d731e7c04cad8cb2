#pragma once
// A MobiFlight board (an Arduino running the MobiFlight firmware) on its USB serial port.
//
// Channels: see board_channels.hpp (KIND.NAME after the board's devices). With `board:` the
// channels are checked when the panel is built (check names what is missing); without it,
// once the board has said what it holds (a channel it does not have degrades the device and
// is named in the reason).
// States:
//   offline   the port is missing, busy, not a MobiFlight board, the board was reset, or the
//             panel's `board:` cannot be placed on it (the reason says which). Missing/lost
//             boards are reopened with backoff (reconnect_ms); outputs written meanwhile are
//             kept (latest per channel) and sent when the board is back.
//   online    the handshake is done: config read (uploaded only when it differed), inputs
//             reported (kTrigger), every output rewritten.
//   degraded  online, but a bound channel is not on the board, or the board complained.
// Writes are coalesced per loop turn (the latest value per channel) and go out as one write.
// stop() sends the park values just written, then closes the port; hand_over() (a reload)
// leaves the port open for the next driver of the same port or serial: no reset, no upload
// when nothing changed.
#include <memory>
#include <string>

#include "drivers/common/pimpl_driver.hpp"
#include "drivers/mobiflight/mobiflight_settings.hpp"

namespace pb::mobiflight {

// The driver's state, shared with the loop handlers it posts (mobiflight_driver.cpp).
struct MobiFlightDriverImpl;

class MobiFlightDriver final : public drivers::PimplDriver<MobiFlightDriverImpl> {
 public:
  // flush() sends what changed now (else it goes at the end of the loop turn).
  MobiFlightDriver(std::string name, MobiFlightSettings settings, std::shared_ptr<drivers::DriverMemory> memory = {});

  // What the board said it is and holds (for `monitor`), "" before it answered.
  std::string board_summary() const;
};

std::unique_ptr<drivers::Driver> make_mobiflight_driver(std::string name, const MobiFlightSettings& settings,
                                                        std::shared_ptr<drivers::DriverMemory> memory);

}  // namespace pb::mobiflight
