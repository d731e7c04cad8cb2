// The YAML device entry of a HID device: what is accepted, and the messages for what is not.
#include "drivers/hid/hid_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::hid {
namespace {

const test::SettingsFamily family{"devices.stick", parse_hid_settings};

TEST(HidSettings, FullMatchWithHexIds) {
  const auto s = family.accept(
      "driver: hid\nmatch: { vid: 0x068e, pid: 0x00f2, serial: \"A1\", usage_page: 0x01, usage: 4, interface: 0 }\n"
      "reconnect: { first_ms: 100, max_ms: 2000 }\n");
  const auto& m = s.match;
  EXPECT_EQ(m.vid, 0x068e);
  EXPECT_EQ(m.pid, 0x00f2);
  EXPECT_EQ(m.serial, "A1");
  EXPECT_EQ(m.usage_page, 1);
  EXPECT_EQ(m.usage, 4);
  EXPECT_EQ(m.interface, 0);
  EXPECT_EQ(s.reconnect.first.count(), 100);
  EXPECT_EQ(s.reconnect.max.count(), 2000);
  EXPECT_EQ(describe(m), "vid 0x068e pid 0x00f2 serial \"A1\" usage_page 0x0001 usage 0x0004 interface 0");
}

TEST(HidSettings, PathAloneIsEnough) {
  const auto s = family.accept("match: { path: /dev/hidraw3 }\n");
  EXPECT_EQ(s.match.path, "/dev/hidraw3");
  EXPECT_EQ(s.reconnect.first.count(), 250);
}

// Absent, a streaming device is read every 8 ms (issue 28: an eighth of a 1 kHz device's
// wake-ups, no report waiting past 10 ms); 0 still reads each report as it comes.
TEST(HidSettings, ReadEveryMsIsReadAndDefaultsToEightMs) {
  EXPECT_EQ(family.accept("match: { vid: 0x068e }\nread_every_ms: 10\n").read_every.count(), 10);
  EXPECT_EQ(family.accept("match: { vid: 0x068e }\n").read_every.count(), 8);
  EXPECT_EQ(family.accept("match: { vid: 0x068e }\nread_every_ms: 0\n").read_every.count(), 0);
}

// Each entry refused, with the texts its messages must hold.
const std::vector<test::Refusal> kRefusals = {
    // Past 50 ms a 1 kHz device overflows hidraw's 63 kept reports: refused, at its line and
    // column, with the valid range.
    {.name = "ReadEveryMsPastFiftyIsRefusedWithTheValidRange",
     .yaml = "match: { vid: 0x068e }\nread_every_ms: 100\n",
     .contains = {"panel.yaml:2:16", "devices.stick.read_every_ms: 100 is out of range; valid: from 0 to 50"}},
    {.name = "MissingMatchIsAnError", .yaml = "driver: hid\n", .contains = {"missing required key 'match'"}},
    {.name = "MatchWithoutVidOrPathSaysWhatIsNeeded",
     .yaml = "match: { serial: X }\n",
     .contains = {"panel.yaml:1:", "match needs vid"}},
    {.name = "VidOutOfRange", .yaml = "match: { vid: 0x10000 }\n", .contains = {"devices.stick.match.vid", "out of range"}},
    {.name = "UnknownMatchKeySuggestsTheClosest",
     .yaml = "match: { vid: 1, seriel: X }\n",
     .contains = {"unknown key 'seriel'", "serial"}},
    {.name = "PathMustBeAHidrawNode", .yaml = "match: { path: /dev/ttyACM0 }\n", .contains = {"expected a hidraw node"}},
    {.name = "PidWithoutVid", .yaml = "match: { pid: 2, path: /dev/hidraw0 }\n", .contains = {"pid needs vid"}},
    {.name = "ReconnectDelaysChecked",
     .yaml = "match: { vid: 1 }\nreconnect: { first_ms: 5000, max_ms: 100 }\n",
     .contains = {"expected 10 <= first_ms <= max_ms <= 3600000, got first_ms 5000, max_ms 100"}},
    {.name = "ReconnectMsIsAPair", .yaml = "match: { vid: 1 }\nreconnect_ms: 100\n", .contains = {"[first, longest]"}},
    {.name = "UnknownDeviceKeyIsAnError",
     .yaml = "match: { vid: 1 }\nreconect_ms: [1, 2]\n",
     .contains = {"unknown key 'reconect_ms'"}},
};

PB_REFUSED_ENTRIES(Hid, family, kRefusals);

}  // namespace
}  // namespace pb::hid
