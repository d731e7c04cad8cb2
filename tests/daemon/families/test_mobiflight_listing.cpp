// `devices`' MobiFlight section over a sysfs tree the test builds (an Arduino Mega's ACM port,
// a Pololu Maestro and an FTDI adapter) with the Mega's /dev node a sim twin's pty: the board's
// identity, the match: and board: to paste; ports of other vendors are not asked.
#include "daemon/families/mobiflight_listing.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <filesystem>
#include <fstream>
#include <thread>

#include "drivers/mobiflight/twin/board_twin.hpp"
#include "fake_sysfs.hpp"
#include "support/test_dir.hpp"

namespace pb::daemon {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct Listing : ::testing::Test {
  fs::path root = test::test_dir_path("pb-mf-listing");
  DiscoveryRoots roots{(root / "sys").string(), (root / "dev").string()};
  Listing() { fs::create_directories(root / "dev/serial/by-id"); }
  ~Listing() override { fs::remove_all(root); }
  void file(const fs::path& p, const std::string& text) { test::sysfs_file(p, text); }
  void usb_tty(const std::string& bus, const std::string& tty, const std::string& vid, const std::string& by_id) {
    auto usb = root / "sys/devices/pci0000:00/usb1" / bus;
    file(usb / "idVendor", vid);
    file(usb / "idProduct", "0042");
    file(usb / "product", "Board");
    test::sysfs_usb_tty(root, usb, tty);
    fs::create_symlink("../../" + tty, root / "dev/serial/by-id" / by_id);
  }
};

TEST_F(Listing, AMegaIsShownWithTheKeysToPasteAndOtherVendorsAreNotAsked) {
  boost::asio::io_context loop;
  mobiflight::BoardTwin::Options o;
  o.link = (root / "dev/ttyACM0").string();  // the twin's pty is the Mega's node
  o.config = "1.22.Btn1:8.24.26.1.Enc1:16.0.40.42.41.10.1.Com1:";
  mobiflight::BoardTwin twin(loop, o);
  usb_tty("1-1", "ttyACM0", "2341", "usb-Arduino__www.arduino.cc__0042_8573-if00");
  usb_tty("1-2", "ttyACM1", "1ffb", "usb-Pololu_Micro_Maestro-if00");
  usb_tty("1-3", "ttyUSB0", "0403", "usb-FTDI_FT232R-if00-port0");
  const auto ports = discover_serial_ports(roots);
  ASSERT_EQ(ports.size(), 3u);
  EXPECT_EQ(ports[0].suggestion,
            "{ driver: mobiflight, port: \"" + (root / "dev/serial/by-id/usb-Arduino__www.arduino.cc__0042_8573-if00").string() + "\" }");
  std::thread t([&] {
    auto work = boost::asio::make_work_guard(loop);
    loop.run();
  });
  const auto text = list_mobiflight_boards(ports, true, {300ms, 300ms, 60s});
  loop.stop();
  t.join();
  const auto by_id = (root / "dev/serial/by-id/usb-Arduino__www.arduino.cc__0042_8573-if00").string();
  EXPECT_NE(text.find("MobiFlight boards (1):\n  " + by_id + "  MobiFlight Mega 'MobiFlight Mega', serial SN-TWN-001, firmware 3.1.1\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("driver: mobiflight, match: { serial: SN-TWN-001 }   (or port: " + by_id + ")"), std::string::npos) << text;
  EXPECT_NE(text.find("      - { button: Btn1, pin: 22 }\n      - { encoder: Enc1, pins: [24, 26], type: 1 }\n"
                      "      - { segment: Com1, pins: { data: 40, clk: 41, cs: 42 }, brightness: 10 }\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("in  encoder.Enc1.up  (pulse per detent)"), std::string::npos) << text;
  EXPECT_EQ(text.find("Maestro"), std::string::npos) << text;  // the Pololu and FTDI ports are not asked
  EXPECT_EQ(twin.received(), (std::vector<std::string>{"9", "12"}));
}

}  // namespace
}  // namespace pb::daemon
