// The HID driver without a device (on the build machine: no matching hidraw node). What it does
// with a device is tested against the real kernel in tests/kernel/vm_hid_driver_test.cpp.
#include "drivers/hid/hid_driver.hpp"
#include "support/driver_events.hpp"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <variant>

namespace pb::hid {
namespace {

using Recorder = pb::test::DriverRecorder;

HidSettings absent() {
  HidSettings s;
  s.match.vid = 0xfffe;  // reserved for testing by no one: no such device here
  s.match.pid = 0x0001;
  s.match.serial = "none";
  return s;
}

TEST(HidDriverWithoutDevice, AcceptsHidNamesRejectsOthersWithTheValidForms) {
  HidDriver drv("panel", absent());
  EXPECT_TRUE(std::holds_alternative<drivers::ChannelId>(drv.bind_input("axis.X")));
  EXPECT_TRUE(std::holds_alternative<drivers::ChannelId>(drv.bind_output("led.1")));
  auto bad = drv.bind_input("throttle");
  ASSERT_TRUE(std::holds_alternative<std::string>(bad));
  const auto& e = std::get<std::string>(bad);
  EXPECT_NE(e.find("device 'panel'"), std::string::npos) << e;
  EXPECT_NE(e.find("'throttle'"), std::string::npos) << e;
  EXPECT_NE(e.find("axis.X"), std::string::npos) << e;
  EXPECT_NE(e.find("usage.0xPPPP.0xUUUU"), std::string::npos) << e;
}

TEST(HidDriverWithoutDevice, SameNameBindsToTheSameId) {
  HidDriver drv("panel", absent());
  auto a = drv.bind_input("button.1");
  auto b = drv.bind_input("button.1");
  auto c = drv.bind_output("button.1");
  EXPECT_EQ(std::get<drivers::ChannelId>(a), std::get<drivers::ChannelId>(b));
  EXPECT_NE(std::get<drivers::ChannelId>(a), std::get<drivers::ChannelId>(c));
}

TEST(HidDriverWithoutDevice, StartsOfflineAndSaysWhatItLooksFor) {
  boost::asio::io_context loop;
  Recorder rec;
  HidDriver drv("panel", absent());
  drv.start(loop, rec);
  EXPECT_EQ(drv.state(), drivers::DeviceState::offline);
  ASSERT_FALSE(rec.states.empty());
  EXPECT_EQ(rec.states.back().first, drivers::DeviceState::offline);
  EXPECT_NE(rec.states.back().second.find("no device matches vid 0xfffe pid 0x0001 serial \"none\""),
            std::string::npos)
      << rec.states.back().second;
  drv.write(std::get<drivers::ChannelId>(drv.bind_output("led.1")), 1.0);  // kept, nothing sent
  EXPECT_EQ(drv.counters().writes_out, 0u);
  EXPECT_TRUE(drv.path().empty());
  drv.stop();
}

}  // namespace
}  // namespace pb::hid
