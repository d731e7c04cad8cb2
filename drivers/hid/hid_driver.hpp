#pragma once
// A USB HID device (joystick, throttle, panel) read through its hidraw node in the Asio loop.
//
// States:
//   offline  no matching device (yet), or it was unplugged (read fails with EIO/ENODEV);
//            inputs hold their last values (no samples, no stale), output writes are kept
//            (latest per channel) and sent when the device comes back;
//   online   the node is open, its report descriptor parsed, every bound channel exists;
//   degraded online, but some bound channels are not on this device (the reason names them
//            and lists what is valid); the others work.
// Hot-plug: a udev monitor (kernel source: works without udevd) re-runs the match on every
// hidraw add; a retry timer with backoff covers a missing monitor. After (re)connecting every
// input report is asked for once (GET_REPORT, hidraw's HIDIOCGINPUT): a joystick with idle
// rate 0 sends nothing until moved, and a lever at rest must still be measured. That first
// report delivers every bound input, changed or not, so consumers re-read the state; a device
// that refuses GET_REPORT (EPIPE, EIO, ENOSYS: said once in the log) is read from the first
// report it sends. After that only changes are delivered.
// Reports shorter than the descriptor says are decoded zero-filled, as the kernel's HID core
// did for its own events while passing the short report on to hidraw unchanged, counted
// (short_reports(), and in `errors`) and logged once per report id (on_fault: the status
// line's last error says so). Recent stable kernels (Debian 12's 6.1.0-58 among them) drop a
// short report in hid-core ("Event data for report N was too short") before hidraw sees it.
// Outputs: write() updates the report image, flush() (once per loop turn, by the daemon)
// sends each changed output report once: one report per change set, never one per LED.
// Output reports are re-sent on reconnect, with the latest values written while away.
// Bindings made while no device is present are accepted when the name has the form of a HID
// channel name (see channel_table.hpp) and checked when the device appears.
// Bindings made while the device is open are decoded from the next report on (the web
// console binds every channel the device lists once it is online, for learn).
#include <memory>
#include <string>

#include "drivers/common/pimpl_driver.hpp"
#include "drivers/hid/hid_settings.hpp"

namespace pb::hid {

// The driver's state, shared with the loop handlers it posts (hid_driver.cpp).
struct HidDriverImpl;

class HidDriver final : public drivers::PimplDriver<HidDriverImpl> {
 public:
  HidDriver(std::string name, HidSettings settings);

  // The hidraw node in use ("" while offline); for `monitor` and tests.
  std::string path() const;
  // Input reports shorter than the descriptor says (decoded zero-filled).
  std::uint64_t short_reports() const;
};

std::unique_ptr<drivers::Driver> make_hid_driver(std::string name, const HidSettings& settings);

}  // namespace pb::hid
