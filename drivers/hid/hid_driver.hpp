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
// hidraw add; a retry timer with backoff covers a missing monitor. After (re)connecting the
// first report delivers every bound input, changed or not, so consumers re-read the state;
// after that only changes are delivered. Output reports are re-sent on reconnect.
// Bindings made while no device is present are accepted when the name has the form of a HID
// channel name (see channel_table.hpp) and checked when the device appears.
// Bindings made while the device is open are decoded from the next report on (the web
// console binds every channel the device lists once it is online, for learn).
#include <memory>
#include <string>

#include "drivers/driver.hpp"
#include "drivers/hid/hid_settings.hpp"

namespace pb::hid {

class HidDriver final : public drivers::Driver {
 public:
  HidDriver(std::string name, HidSettings settings);
  ~HidDriver() override;

  drivers::BindResult bind_input(std::string_view channel) override;
  drivers::BindResult bind_output(std::string_view channel) override;
  void start(boost::asio::io_context& loop, drivers::DriverEvents& events) override;
  void write(drivers::ChannelId channel, double value) override;
  void stop() override;

  drivers::DeviceState state() const override;
  drivers::Counters counters() const override;
  std::vector<drivers::ChannelInfo> channels() const override;

  // The hidraw node in use ("" while offline); for `monitor` and tests.
  std::string path() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;  // shared with pending loop handlers, which check it is alive
};

std::unique_ptr<drivers::Driver> make_hid_driver(std::string name, const HidSettings& settings);

}  // namespace pb::hid
