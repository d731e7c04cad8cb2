// The YAML device entry of a HID device: what is accepted, and the messages for what is not.
#include "drivers/hid/hid_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::hid {
namespace {

using Parsed = test::ParsedSettings<HidSettings>;
Parsed parse(const std::string& yaml) { return test::parse_settings(yaml, "devices.stick", parse_hid_settings); }

TEST(HidSettings, FullMatchWithHexIds) {
  auto p = parse("driver: hid\nmatch: { vid: 0x068e, pid: 0x00f2, serial: \"A1\", usage_page: 0x01, usage: 4, interface: 0 }\n"
                 "reconnect: { first_ms: 100, max_ms: 2000 }\n");
  ASSERT_TRUE(p.settings) << p.messages;
  const auto& m = p.settings->match;
  EXPECT_EQ(m.vid, 0x068e);
  EXPECT_EQ(m.pid, 0x00f2);
  EXPECT_EQ(m.serial, "A1");
  EXPECT_EQ(m.usage_page, 1);
  EXPECT_EQ(m.usage, 4);
  EXPECT_EQ(m.interface, 0);
  EXPECT_EQ(p.settings->reconnect.first.count(), 100);
  EXPECT_EQ(p.settings->reconnect.max.count(), 2000);
  EXPECT_EQ(describe(m), "vid 0x068e pid 0x00f2 serial \"A1\" usage_page 0x0001 usage 0x0004 interface 0");
}

TEST(HidSettings, PathAloneIsEnough) {
  auto p = parse("match: { path: /dev/hidraw3 }\n");
  ASSERT_TRUE(p.settings) << p.messages;
  EXPECT_EQ(p.settings->match.path, "/dev/hidraw3");
  EXPECT_EQ(p.settings->reconnect.first.count(), 250);
}

// Absent, a streaming device is read every 8 ms (issue 28: an eighth of a 1 kHz device's
// wake-ups, no report waiting past 10 ms); 0 still reads each report as it comes.
TEST(HidSettings, ReadEveryMsIsReadAndDefaultsToEightMs) {
  auto p = parse("match: { vid: 0x068e }\nread_every_ms: 10\n");
  ASSERT_TRUE(p.settings) << p.messages;
  EXPECT_EQ(p.settings->read_every.count(), 10);
  auto d = parse("match: { vid: 0x068e }\n");
  ASSERT_TRUE(d.settings) << d.messages;
  EXPECT_EQ(d.settings->read_every.count(), 8);
  auto z = parse("match: { vid: 0x068e }\nread_every_ms: 0\n");
  ASSERT_TRUE(z.settings) << z.messages;
  EXPECT_EQ(z.settings->read_every.count(), 0);
}

// Past 50 ms a 1 kHz device overflows hidraw's 63 kept reports: refused, at its line and
// column, with the valid range.
TEST(HidSettings, ReadEveryMsPastFiftyIsRefusedWithTheValidRange) {
  auto p = parse("match: { vid: 0x068e }\nread_every_ms: 100\n");
  EXPECT_FALSE(p.settings);
  EXPECT_NE(p.messages.find("panel.yaml:2:16"), std::string::npos) << p.messages;
  EXPECT_NE(p.messages.find("devices.stick.read_every_ms: 100 is out of range; valid: from 0 to 50"), std::string::npos)
      << p.messages;
}

TEST(HidSettings, MissingMatchIsAnError) {
  auto p = parse("driver: hid\n");
  EXPECT_FALSE(p.settings);
  EXPECT_NE(p.messages.find("missing required key 'match'"), std::string::npos) << p.messages;
}

TEST(HidSettings, MatchWithoutVidOrPathSaysWhatIsNeeded) {
  auto p = parse("match: { serial: X }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_NE(p.messages.find("panel.yaml:1:"), std::string::npos) << p.messages;
  EXPECT_NE(p.messages.find("match needs vid"), std::string::npos) << p.messages;
}

TEST(HidSettings, VidOutOfRange) {
  auto p = parse("match: { vid: 0x10000 }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_NE(p.messages.find("devices.stick.match.vid"), std::string::npos) << p.messages;
  EXPECT_NE(p.messages.find("out of range"), std::string::npos) << p.messages;
}

TEST(HidSettings, UnknownMatchKeySuggestsTheClosest) {
  auto p = parse("match: { vid: 1, seriel: X }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_NE(p.messages.find("unknown key 'seriel'"), std::string::npos) << p.messages;
  EXPECT_NE(p.messages.find("serial"), std::string::npos) << p.messages;
}

TEST(HidSettings, PathMustBeAHidrawNode) {
  auto p = parse("match: { path: /dev/ttyACM0 }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_NE(p.messages.find("expected a hidraw node"), std::string::npos) << p.messages;
}

TEST(HidSettings, PidWithoutVid) {
  auto p = parse("match: { pid: 2, path: /dev/hidraw0 }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_NE(p.messages.find("pid needs vid"), std::string::npos) << p.messages;
}

TEST(HidSettings, ReconnectDelaysChecked) {
  auto p = parse("match: { vid: 1 }\nreconnect: { first_ms: 5000, max_ms: 100 }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_NE(p.messages.find("expected 10 <= first_ms <= max_ms <= 3600000, got first_ms 5000, max_ms 100"), std::string::npos)
      << p.messages;
  auto q = parse("match: { vid: 1 }\nreconnect_ms: 100\n");
  EXPECT_FALSE(q.settings);
  EXPECT_NE(q.messages.find("[first, longest]"), std::string::npos) << q.messages;
}

TEST(HidSettings, UnknownDeviceKeyIsAnError) {
  auto p = parse("match: { vid: 1 }\nreconect_ms: [1, 2]\n");
  EXPECT_FALSE(p.settings);
  EXPECT_NE(p.messages.find("unknown key 'reconect_ms'"), std::string::npos) << p.messages;
}

}  // namespace
}  // namespace pb::hid
