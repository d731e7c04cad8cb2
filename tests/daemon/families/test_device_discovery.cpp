// daemon/device_discovery over a sysfs and /dev tree the test builds in a temporary folder
// (the same shapes the kernel makes: class links into the device tree, USB ancestors with
// idVendor). The GPIO chip ioctl needs a real chip: tests/kernel runs `panelbridge devices`
// in the VM for that.
#include "daemon/families/device_discovery.hpp"

#include <boost/asio/io_context.hpp>
#include "daemon/runtime/panel_runtime.hpp"
#include "fake_sysfs.hpp"
#include "support/test_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace pb::daemon {
namespace {

namespace fs = std::filesystem;

struct FakeSysfs : ::testing::Test {
  fs::path root;
  DiscoveryRoots roots;
  void SetUp() override {
    root = test::test_dir_path("pb-discovery");
    fs::remove_all(root);
    roots = {(root / "sys").string(), (root / "dev").string()};
    fs::create_directories(root / "dev");
  }
  void TearDown() override { fs::remove_all(root); }
  // What a user does with `devices` output: paste each snippet under `devices:` after a name,
  // and run `check` (here: the same load and build, nothing opened).
  static void expect_passes_check(const std::vector<FoundDevice>& found) {
    int n = 0;
    for (const auto& d : found) expect_snippet_passes_check("dev" + std::to_string(++n) + ": " + d.suggestion);
  }
  static void expect_snippet_passes_check(const std::string& line) {
    const std::string text = "panel: pasted\ndevices:\n  " + line + "\n";
    Diagnostics diags;
    auto panel = config::load_panel_text(text, "pasted.yaml", diags);
    std::unique_ptr<PanelRuntime> rt;
    boost::asio::io_context loop;
    if (panel) rt = PanelRuntime::build(*panel, loop, {}, diags);
    EXPECT_TRUE(rt) << text << diags.format();
    EXPECT_EQ(diags.items().size(), 0u) << text << diags.format();
  }
  void file(const fs::path& p, const std::string& text) { test::sysfs_file(p, text); }
  // A USB device with one interface holding `tty`, linked from /sys/class/tty like the kernel does.
  void usb_tty(const std::string& tty, const std::string& vid, const std::string& pid, const std::string& product,
               const std::string& serial) {
    auto usb = root / "sys/devices/pci0000:00/usb1/1-1";
    file(usb / "idVendor", vid);
    file(usb / "idProduct", pid);
    file(usb / "product", product);
    file(usb / "manufacturer", "Maker");
    if (!serial.empty()) file(usb / "serial", serial);
    test::sysfs_usb_tty(root, usb, tty);
  }
};

TEST_F(FakeSysfs, MaestroAcmPortSuggestsTheMaestroFamilyByItsStableLink) {
  usb_tty("ttyACM0", "1ffb", "0089", "Pololu Micro Maestro 6-Servo Controller", "00012345");
  fs::create_directories(root / "dev/serial/by-id");
  fs::create_symlink("../../ttyACM0", root / "dev/serial/by-id/usb-Pololu_Micro_Maestro_00012345-if00");
  auto found = discover_serial_ports(roots);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].path, (root / "dev/ttyACM0").string());
  EXPECT_EQ(found[0].description, "USB 1ffb:0089 Maker Pololu Micro Maestro 6-Servo Controller (serial 00012345)");
  EXPECT_EQ(found[0].suggestion, "{ driver: maestro, port: \"" +
                                     (root / "dev/serial/by-id/usb-Pololu_Micro_Maestro_00012345-if00").string() + "\" }");
  expect_passes_check(found);
}

TEST_F(FakeSysfs, OtherUsbSerialSuggestsModbusAndPlaceholderUartsAreSkipped) {
  usb_tty("ttyUSB0", "0403", "6001", "FT232R USB UART", "");
  // ttyS5: a legacy placeholder the kernel creates with no driver behind it.
  fs::create_directories(root / "sys/devices/platform/serial8250/tty/ttyS5/device");
  fs::create_directory_symlink(root / "sys/devices/platform/serial8250/tty/ttyS5", root / "sys/class/tty/ttyS5");
  // ttyS1: a placeholder of the 8250 driver: a driver, but UART type 0 (PORT_UNKNOWN).
  fs::create_directories(root / "sys/devices/platform/serial8250/tty/ttyS1");
  fs::create_directories(root / "sys/devices/platform/serial8250/driver");
  fs::create_directory_symlink(root / "sys/devices/platform/serial8250", root / "sys/devices/platform/serial8250/tty/ttyS1/device");
  file(root / "sys/devices/platform/serial8250/tty/ttyS1/type", "0");
  fs::create_directory_symlink(root / "sys/devices/platform/serial8250/tty/ttyS1", root / "sys/class/tty/ttyS1");
  // tty1: a virtual console, not a serial port at all.
  fs::create_directories(root / "sys/devices/virtual/tty/tty1");
  fs::create_directory_symlink(root / "sys/devices/virtual/tty/tty1", root / "sys/class/tty/tty1");
  auto found = discover_serial_ports(roots);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].description, "USB 0403:6001 Maker FT232R USB UART");
  EXPECT_EQ(found[0].suggestion, "{ driver: modbus, rtu: { port: \"" + (root / "dev/ttyUSB0").string() +
                                     "\", baud: 19200 }, channels: [{ name: reg0, unit: 1, table: holding, address: 0 }] }");
  expect_passes_check(found);
}

TEST_F(FakeSysfs, ARealUartIsListedWithItsDriverModule) {
  fs::create_directories(root / "sys/bus/amba/drivers/uart-pl011");
  fs::create_directories(root / "sys/devices/platform/soc/uart0");
  fs::create_directory_symlink(root / "sys/bus/amba/drivers/uart-pl011", root / "sys/devices/platform/soc/uart0/driver");
  fs::create_directories(root / "sys/devices/platform/soc/uart0/tty/ttyAMA0");
  fs::create_directory_symlink(root / "sys/devices/platform/soc/uart0", root / "sys/devices/platform/soc/uart0/tty/ttyAMA0/device");
  file(root / "sys/devices/platform/soc/uart0/tty/ttyAMA0/type", "95");
  fs::create_directories(root / "sys/class/tty");
  fs::create_directory_symlink(root / "sys/devices/platform/soc/uart0/tty/ttyAMA0", root / "sys/class/tty/ttyAMA0");
  auto found = discover_serial_ports(roots);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].path, (root / "dev/ttyAMA0").string());
  EXPECT_EQ(found[0].description, "serial port (uart-pl011)");
  EXPECT_EQ(found[0].suggestion, "{ driver: modbus, rtu: { port: \"" + (root / "dev/ttyAMA0").string() +
                                     "\", baud: 19200 }, channels: [{ name: reg0, unit: 1, table: holding, address: 0 }] }");
  expect_passes_check(found);
}

TEST_F(FakeSysfs, I2cBusesWithTheirAdapterNames) {
  file(root / "sys/class/i2c-dev/i2c-1/name", "bcm2835 (i2c@7e804000)");
  file(root / "sys/class/i2c-dev/i2c-0/name", "SMBus stub driver");
  auto found = discover_i2c_buses(roots);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].path, (root / "dev/i2c-0").string());
  EXPECT_EQ(found[0].description, "SMBus stub driver");
  EXPECT_EQ(found[1].description, "bcm2835 (i2c@7e804000)");
  EXPECT_EQ(found[1].suggestion, "{ driver: pca9685, bus: \"/dev/i2c-1\", address: 0x40 }");
  expect_passes_check(found);
}

TEST_F(FakeSysfs, OnlyCanTypeNetworkInterfaces) {
  file(root / "sys/class/net/eth0/type", "1");
  file(root / "sys/class/net/can0/type", "280");
  file(root / "sys/class/net/can0/operstate", "up");
  file(root / "sys/class/net/vcan0/type", "280");
  auto found = discover_can_interfaces(roots);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].path, "can0");
  EXPECT_EQ(found[0].description, "CAN interface (up)");
  EXPECT_EQ(found[0].suggestion, "{ driver: can, interface: \"can0\" }");
  EXPECT_EQ(found[1].description, "CAN interface");
  expect_passes_check(found);
}

TEST_F(FakeSysfs, NothingThereIsAnEmptyListNotAnError) {
  EXPECT_TRUE(discover_serial_ports(roots).empty());
  EXPECT_TRUE(discover_i2c_buses(roots).empty());
  EXPECT_TRUE(discover_can_interfaces(roots).empty());
  EXPECT_TRUE(discover_gpio_chips(roots).empty());
}

TEST_F(FakeSysfs, AGpioChipNodeThatIsNotAChipIsListedAsUnreadable) {
  file(root / "dev/gpiochip3", "");  // a plain file: the chip-info ioctl fails on it
  auto found = discover_gpio_chips(roots);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].description, "GPIO chip (not readable by this user)");
  EXPECT_EQ(found[0].suggestion, "{ driver: gpio, chip: \"gpiochip3\", inputs: { line0: { line: 0 } } }");
  expect_passes_check(found);
}

TEST_F(FakeSysfs, TheHidSnippetPassesCheckWithSerialAndInterface) {
  hid::HidDeviceInfo d;
  d.vid = 0x2341;
  d.pid = 0x8037;
  d.serial = "HIDAF";
  d.interface = 2;
  EXPECT_EQ(hid_snippet(d), "{ driver: hid, match: { vid: 0x2341, pid: 0x8037, serial: \"HIDAF\", interface: 2 } }");
  expect_snippet_passes_check("hid1: " + hid_snippet(d));
  hid::HidDeviceInfo bare;
  bare.vid = 0x068e;
  bare.pid = 0x00f2;
  EXPECT_EQ(hid_snippet(bare), "{ driver: hid, match: { vid: 0x068e, pid: 0x00f2 } }");
  expect_snippet_passes_check("hid2: " + hid_snippet(bare));
}

TEST(YamlQuoted, QuotesAndBackslashesAreEscaped) {
  EXPECT_EQ(yaml_quoted("/dev/serial/by-id/usb-A_B:1.0"), "\"/dev/serial/by-id/usb-A_B:1.0\"");
  EXPECT_EQ(yaml_quoted("a\"b\\c"), "\"a\\\"b\\\\c\"");
}

}  // namespace
}  // namespace pb::daemon
