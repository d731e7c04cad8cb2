#pragma once
// A PCA9685 16-channel, 12-bit PWM chip on a Linux I2C bus, driving servos (or servo-driven
// gauges): output channels servo.0 .. servo.15, each taking a pulse width in microseconds.
//
// Values: a write of P us sets ON = 0 and OFF = round(P / period x 4096) (see
// pca9685_registers.hpp); a pulse that is negative or not shorter than the period is refused
// (counted in `errors`, the channel keeps its last pulse). release(ch) sets the channel full
// off (LEDn_OFF_H bit 4): no pulse, so a parked servo stops hunting; the next write drives it.
// A release right after a write whose pulse is unsent goes out in a second transfer after it,
// so the park pulse is not lost.
// Writes are coalesced: they update the register image, and flush() (the daemon calls it once
// per loop turn) sends every changed channel in ONE auto-increment transfer (update planner),
// so the needles of one change set move in the same PWM period. A release (which the daemon
// does not follow with a flush) is sent from a flush the driver posts to the loop.
//
// States:
//   offline   the bus cannot be opened, the chip does not ACK, or a transfer failed: the
//             reason names the bus and the address; reopened with backoff (reconnect_ms);
//             writes and releases keep updating the image;
//   (opening) the init sequence runs (SLEEP, PRE_SCALE, MODE2, wake, 500 us, RESTART) on the
//             worker: the state stays offline until it is done;
//   online    initialised; after every (re)open all channels ever written or released are
//             sent again (the chip may have lost power and be back at full off).
// stop(): the daemon has written the park values; they are sent at once (after the init, if it
// was still running) and stop() waits for them, at most a second. Then `on_stop: hold`
// (default) leaves the chip pulsing the park values (servos hold their position under power),
// `on_stop: release` sets every bound channel full off. The bus is closed either way.
// Transfers are blocking ioctls (about 1.6 ms for all sixteen channels at 400 kHz, the
// adapter's timeout on a hung bus), so they run on a thread of the device's own
// (i2c_worker.hpp), one at a time: changes made while one is on the bus wait in the image and
// go together in the next.
#include <memory>
#include <string>

#include "drivers/common/pimpl_driver.hpp"
#include "drivers/pca9685/i2c_transport.hpp"
#include "drivers/pca9685/pca9685_settings.hpp"

namespace pb::i2c {

// The driver's state, shared with the loop handlers it posts (pca9685_driver.cpp).
struct Pca9685DriverImpl;

class Pca9685Driver final : public drivers::PimplDriver<Pca9685DriverImpl> {
 public:
  // `opener` defaults to I2cDev::open(settings.bus, settings.address).
  Pca9685Driver(std::string name, Pca9685Settings settings, TransportOpener opener = {});

  // True while the init or a transfer is on the worker (tests wait for it to end).
  bool on_bus() const;
};

std::unique_ptr<drivers::Driver> make_pca9685_driver(std::string name, const Pca9685Settings& settings);

}  // namespace pb::i2c
