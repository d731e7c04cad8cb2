// Ids that tools print in hex: lsusb's 2341:8037 (HID vid/pid), the HID usage tables
// (usage_page, usage), i2cdetect's 40 (PCA9685 address), candump's 123 (CAN id, mask). YAML
// reads `vid: 2341` as the decimal 2341 (0x0925), a device that is not there: 0x2341 and
// "2341" are read as hex, a bare decimal from 10 up is an error showing the hex to write.
#include <gtest/gtest.h>

#include "check_lines.hpp"

namespace pb::config {
namespace {

using test::Lines;

Lines hid(const std::string& match) {
  return test::check_lines("panel: t\ndevices:\n  stick: { driver: hid, match: { " + match + " } }\n");
}

TEST(HexIds, HexAndQuotedHexAreAccepted) {
  EXPECT_EQ(hid("vid: 0x2341, pid: 0x8037"), Lines{});
  EXPECT_EQ(hid("vid: \"2341\", pid: '8037'"), Lines{});
  EXPECT_EQ(hid("vid: 23a1, pid: 80AB"), Lines{});  // hex letters: text in YAML, read as hex
  EXPECT_EQ(hid("vid: 0x1ffb, usage_page: 1, usage: 4"), Lines{});  // 0..9 read the same either way
}

TEST(HexIds, ABareDecimalIsAnErrorShowingTheHexToWrite) {
  EXPECT_EQ(hid("vid: 2341, pid: 0x8037"),
            Lines{"p.yaml:3:39: error: devices.stick.match.vid: 2341 is a decimal number here (0x0925); ids are hex "
                  "as lsusb prints them: write vid: 0x2341 (or \"2341\"), or vid: 0x0925 if decimal 2341 is meant"});
  EXPECT_EQ(hid("vid: 0x2341, pid: 8037"),
            Lines{"p.yaml:3:52: error: devices.stick.match.pid: 8037 is a decimal number here (0x1f65); ids are hex "
                  "as lsusb prints them: write pid: 0x8037 (or \"8037\"), or pid: 0x1f65 if decimal 8037 is meant"});
  EXPECT_EQ(hid("vid: 0x2341, usage_page: 12"),
            Lines{"p.yaml:3:59: error: devices.stick.match.usage_page: 12 is a decimal number here (0x000c); ids are "
                  "hex as the HID usage tables list them: write usage_page: 0x12 (or \"12\"), or usage_page: 0x000c "
                  "if decimal 12 is meant"});
}

TEST(HexIds, OutOfRangeAndNotHex) {
  EXPECT_EQ(hid("vid: 0x12345"),
            Lines{"p.yaml:3:39: error: devices.stick.match.vid: 0x12345 is out of range; valid: 0x0 to 0xffff"});
  EXPECT_EQ(hid("vid: \"23g1\""),
            Lines{"p.yaml:3:39: error: devices.stick.match.vid: expected an id in hex such as 0x2341 (or \"2341\"), "
                  "got '23g1'"});
  // A decimal whose digits read as hex are out of range gets only the hex of the decimal.
  EXPECT_EQ(hid("vid: 99999"),
            Lines{"p.yaml:3:39: error: devices.stick.match.vid: 99999 is a decimal number here (0x1869f); ids are hex "
                  "as lsusb prints them: write vid: 0x99999 (or \"99999\")"});
}

TEST(HexIds, Pca9685AddressAsI2cdetectShowsIt) {
  const std::string head = "panel: t\ndevices:\n  servos: { driver: pca9685, bus: 1, address: ";
  EXPECT_EQ(test::check_lines(head + "0x41 }\n"), Lines{});
  EXPECT_EQ(test::check_lines(head + "\"41\" }\n"), Lines{});
  EXPECT_EQ(test::check_lines(head + "41 }\n"),
            Lines{"p.yaml:3:47: error: devices.servos.address: 41 is a decimal number here (0x29); ids are hex as "
                  "i2cdetect shows them: write address: 0x41 (or \"41\"), or address: 0x29 if decimal 41 is meant"});
}

TEST(HexIds, CanIdAndMaskAsCandumpPrintsThem) {
  const std::string head = "panel: t\ndevices:\n  bus:\n    driver: can\n    interface: vcan0\n    signals:\n"
                           "      - { name: a, start_bit: 0, length: 8, ";
  EXPECT_EQ(test::check_lines(head + "id: 0x123 }\n"), Lines{});
  EXPECT_EQ(test::check_lines(head + "id: \"123\", mask: \"7F0\" }\n"), Lines{});
  EXPECT_EQ(test::check_lines(head + "id: 291 }\n"),
            Lines{"p.yaml:7:49: error: devices.bus.signals[0].id: 291 is a decimal number here (0x123); ids are hex as "
                  "candump prints them: write id: 0x291 (or \"291\"), or id: 0x123 if decimal 291 is meant"});
  // 11 bits unless extended.
  EXPECT_EQ(test::check_lines(head + "id: 0x800 }\n"),
            Lines{"p.yaml:7:49: error: devices.bus.signals[0].id: 0x800 is out of range; valid: 0x0 to 0x7ff"});
}

}  // namespace
}  // namespace pb::config
