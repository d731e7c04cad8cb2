// Runs INSIDE the test VM: a real USB HID device (dummy_hcd + a configfs gadget with the HID
// function) enumerates through usbhid with the vid, pid and serial we chose, and the HID driver
// matches it, reads it, and follows an unplug (UDC unbound) and replug.
#include <boost/asio/io_context.hpp>
#include <gtest/gtest.h>

#include <functional>
#include <thread>
#include <variant>

#include "../drivers/hid/real_descriptors.hpp"
#include "drivers/hid/hid_driver.hpp"
#include "drivers/hid/hid_enumeration.hpp"
#include "usb_gadget.hpp"
#include "support/run_loop.hpp"
#include "support/driver_events.hpp"

namespace pb::hid {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;

using Recorder = pb::test::DriverRecorder;

bool run_until(boost::asio::io_context& loop, const std::function<bool()>& done, std::chrono::seconds limit = 30s) {
  return test::run_loop_until(loop, done, limit, 20ms);
}

TEST(HidDriverOnUsbGadget, MatchesByIdsSerialInterfaceAndReads) {
  pb::testing::UsbHidGadget gadget("pbjoy", 0x1209, 0xba56, "PB-GADGET-1", testdata::arduino_joystick_library, 28);
  boost::asio::io_context loop;
  Recorder rec;
  HidSettings s;
  s.match.vid = 0x1209;
  s.match.pid = 0xba56;
  s.match.serial = "PB-GADGET-1";
  s.match.interface = 0;
  s.match.usage_page = 0x01;
  s.match.usage = 0x04;
  s.reconnect.first = 50ms;
  s.reconnect.max = 250ms;
  HidDriver drv("gadget", s);
  auto b3 = drv.bind_input("button.3");
  auto y = drv.bind_input("axis.Y.raw");
  ASSERT_TRUE(std::holds_alternative<ChannelId>(b3));
  ASSERT_TRUE(std::holds_alternative<ChannelId>(y));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; })) << "usbhid never bound it";

  bool listed = false;
  for (const auto& d : list_hid_devices())
    if (d.serial == "PB-GADGET-1") listed = d.interface == 0 && d.vid == 0x1209 && !d.channels.empty();
  EXPECT_TRUE(listed);

  std::vector<std::uint8_t> rep(28, 0);
  rep[0] = 0x03;
  rep[1] = 0x04;  // button 3
  rep[5] = 0x88;
  rep[8] = 0x39, rep[9] = 0x30;  // Y = 0x3039
  // The host polls the IN endpoint once hidraw is open; give it a moment, then send.
  loop.restart();
  loop.run_for(200ms);
  std::thread writer([&] { gadget.send(rep); });
  bool got = run_until(loop, [&] { return rec.samples.size() >= 2; });
  writer.join();
  ASSERT_TRUE(got) << "no report through usbhid";
  for (const auto& [c, v] : rec.samples) {
    if (c == std::get<ChannelId>(b3)) {
      EXPECT_EQ(v, 1.0);
    }
    if (c == std::get<ChannelId>(y)) {
      EXPECT_EQ(v, 12345.0);
    }
  }

  gadget.unplug();
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::offline; })) << "unplug not seen";
  gadget.plug();
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; })) << "replug not seen";
  EXPECT_EQ(drv.counters().reconnects, 1u);
  drv.stop();
}

}  // namespace
}  // namespace pb::hid
