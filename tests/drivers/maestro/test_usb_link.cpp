// The native USB link when no Maestro is plugged in (this machine has none; the VM test
// kernel.maestro_ffs_usb has one): the driver stays offline and says what it looked for.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include "drivers/maestro/maestro_driver.hpp"
#include "drivers/maestro/usb_link.hpp"

namespace pb::maestro {
namespace {

struct Recorder : drivers::DriverEvents {
  std::string reason;
  void on_sample(drivers::ChannelId, double, drivers::Clock::time_point) override {}
  void on_state(drivers::DeviceState, std::string_view r) override { reason = r; }
};

TEST(MaestroUsbLink, NoDeviceNamesTheIdsAndSerialItLookedFor) {
  UsbLink link(model_by_name("mini18"), "00099999");
  std::string why;
  ASSERT_FALSE(link.open(why));
  EXPECT_FALSE(link.is_open());
  // Either libusb cannot start here (no /dev/bus/usb) or it lists no such device.
  if (why.rfind("libusb_init", 0) != 0) {
    EXPECT_NE(why.find("no Maestro on USB 1ffb:008b (Mini Maestro 18) with serial 00099999; Pololu devices found: "),
              std::string::npos)
        << why;
  }
}

TEST(MaestroUsbLink, DriverWithoutPortUsesUsbAndStaysOffline) {
  boost::asio::io_context loop;
  Recorder rec;
  MaestroSettings s;
  MaestroDriver drv("servos", s);
  drv.start(loop, rec);
  EXPECT_EQ(drv.state(), drivers::DeviceState::offline);
  EXPECT_EQ(rec.reason.rfind("device 'servos' (maestro): ", 0), 0u) << rec.reason;
  EXPECT_TRUE(rec.reason.find("1ffb:0089/008a/008b/008c") != std::string::npos || rec.reason.find("libusb_init") != std::string::npos)
      << rec.reason;
  drv.stop();
}

}  // namespace
}  // namespace pb::maestro
