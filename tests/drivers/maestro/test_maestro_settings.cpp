// The YAML device entry of a Maestro: what is accepted, and the FILE:LINE:COL messages for what
// is not (each names the key and what would be valid).
#include "drivers/maestro/maestro_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::maestro {
namespace {

using Parsed = test::ParsedSettings<MaestroSettings>;
Parsed parse(const std::string& yaml) { return test::parse_settings(yaml, "devices.maestro", parse_maestro_settings); }

bool has(const Parsed& p, const std::string& text) { return test::has_message(p, text); }

TEST(MaestroSettings, SerialEntryWithEverything) {
  auto p = parse(
      "driver: maestro\nport: /dev/ttyACM0\ndevice_number: 12\nmodel: mini12\n"
      "channels:\n  servo.0: { speed: 20, acceleration: 5 }\n  servo.11: { speed: 0 }\n"
      "poll: 250ms\nreconnect: { first_ms: 100, max_ms: 2000 }\n");
  ASSERT_TRUE(p.settings) << p.messages;
  const auto& s = *p.settings;
  EXPECT_EQ(s.port, "/dev/ttyACM0");
  EXPECT_EQ(s.device_number, 12);
  ASSERT_NE(s.model, nullptr);
  EXPECT_EQ(s.model->channels, 12u);
  ASSERT_EQ(s.channels.size(), 2u);
  EXPECT_EQ(s.channels.at(0).speed, 20);
  EXPECT_EQ(s.channels.at(0).acceleration, 5);
  EXPECT_EQ(s.channels.at(11).speed, 0);
  EXPECT_FALSE(s.channels.at(11).acceleration);
  EXPECT_EQ(s.poll.count(), 250);
  EXPECT_EQ(s.reconnect.first.count(), 100);
  EXPECT_EQ(s.reconnect.max.count(), 2000);
}

TEST(MaestroSettings, UsbEntryDefaults) {
  auto p = parse("driver: maestro\nserial: \"00012345\"\n");
  ASSERT_TRUE(p.settings) << p.messages;
  EXPECT_FALSE(p.settings->port);
  EXPECT_EQ(p.settings->serial, "00012345");
  EXPECT_EQ(p.settings->poll.count(), 100);
  EXPECT_EQ(p.settings->model, nullptr);
  EXPECT_EQ(p.settings->channel_limit(), 24u);
}

TEST(MaestroSettings, DurationsTakeMillisecondsOrSeconds) {
  EXPECT_EQ(parse_duration("100ms")->count(), 100);
  EXPECT_EQ(parse_duration("0.5s")->count(), 500);
  EXPECT_FALSE(parse_duration("100"));
  EXPECT_FALSE(parse_duration("fast"));
  EXPECT_FALSE(parse_duration("ms"));
}

TEST(MaestroSettings, SerialWithPortAndDeviceNumberWithoutPortAreErrors) {
  auto a = parse("driver: maestro\nport: /dev/ttyACM0\nserial: \"1\"\n");
  EXPECT_FALSE(a.settings);
  EXPECT_TRUE(has(a, "panel.yaml:3:9: error: devices.maestro.serial: picks a Maestro on native USB")) << a.messages;
  auto b = parse("driver: maestro\ndevice_number: 3\n");
  EXPECT_FALSE(b.settings);
  EXPECT_TRUE(has(b, "panel.yaml:2:16: error: devices.maestro.device_number: selects the Pololu protocol")) << b.messages;
}

TEST(MaestroSettings, OutOfRangeValuesNameTheRange) {
  auto p = parse("driver: maestro\nport: /dev/ttyACM0\ndevice_number: 128\nchannels:\n  servo.0: { acceleration: 300 }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:3:16:")) << p.messages;
  EXPECT_TRUE(has(p, "127")) << p.messages;
  EXPECT_TRUE(has(p, "panel.yaml:5:28:")) << p.messages;
  EXPECT_TRUE(has(p, "255")) << p.messages;
}

TEST(MaestroSettings, ChannelKeysMustBeServosOfTheModel) {
  auto p = parse("driver: maestro\nmodel: micro6\nchannels:\n  servo.6: { speed: 1 }\n  led.1: { speed: 1 }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:4:3: error: devices.maestro.channels: unknown channel 'servo.6'; expected servo.0 .. servo.5 (Micro Maestro 6)"))
      << p.messages;
  EXPECT_TRUE(has(p, "panel.yaml:5:3: error: devices.maestro.channels: unknown channel 'led.1'")) << p.messages;
}

TEST(MaestroSettings, UnknownKeysModelAndPollAreReportedWithWhatIsValid) {
  auto p = parse("driver: maestro\nmodel: mini13\npoll: 5ms\nchannels:\n  servo.0: { sped: 1 }\nprot: /dev/ttyACM0\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:2:8: error: devices.maestro.model: unknown model 'mini13' (did you mean 'mini12'?); valid: micro6, mini12, mini18, mini24"))
      << p.messages;
  EXPECT_TRUE(has(p, "panel.yaml:3:7: error: devices.maestro.poll: expected a period from 10ms to 60s")) << p.messages;
  EXPECT_TRUE(has(p, "sped")) << p.messages;
  EXPECT_TRUE(has(p, "prot")) << p.messages;
  EXPECT_TRUE(has(p, "did you mean 'port'")) << p.messages;
}

}  // namespace
}  // namespace pb::maestro
