// The YAML device entry of a Maestro: what is accepted, and the FILE:LINE:COL messages for what
// is not (each names the key and what would be valid).
#include "drivers/maestro/maestro_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::maestro {
namespace {

const test::SettingsFamily family{"devices.maestro", parse_maestro_settings};

TEST(MaestroSettings, SerialEntryWithEverything) {
  const auto s = family.accept(
      "driver: maestro\nport: /dev/ttyACM0\ndevice_number: 12\nmodel: mini12\n"
      "channels:\n  servo.0: { speed: 20, acceleration: 5 }\n  servo.11: { speed: 0 }\n"
      "poll: 250ms\nreconnect: { first_ms: 100, max_ms: 2000 }\n");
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
  const auto s = family.accept("driver: maestro\nserial: \"00012345\"\n");
  EXPECT_FALSE(s.port);
  EXPECT_EQ(s.serial, "00012345");
  EXPECT_EQ(s.poll.count(), 100);
  EXPECT_EQ(s.model, nullptr);
  EXPECT_EQ(s.channel_limit(), 24u);
}

TEST(MaestroSettings, DurationsTakeMillisecondsOrSeconds) {
  EXPECT_EQ(parse_duration("100ms")->count(), 100);
  EXPECT_EQ(parse_duration("0.5s")->count(), 500);
  EXPECT_FALSE(parse_duration("100"));
  EXPECT_FALSE(parse_duration("fast"));
  EXPECT_FALSE(parse_duration("ms"));
}

// Each entry refused, with the texts its messages must hold.
const std::vector<test::Refusal> kRefusals = {
    {.name = "SerialWithPortIsAnError",
     .yaml = "driver: maestro\nport: /dev/ttyACM0\nserial: \"1\"\n",
     .contains = {"panel.yaml:3:9: error: devices.maestro.serial: picks a Maestro on native USB"}},
    {.name = "DeviceNumberWithoutPortIsAnError",
     .yaml = "driver: maestro\ndevice_number: 3\n",
     .contains = {"panel.yaml:2:16: error: devices.maestro.device_number: selects the Pololu protocol"}},
    {.name = "OutOfRangeValuesNameTheRange",
     .yaml = "driver: maestro\nport: /dev/ttyACM0\ndevice_number: 128\nchannels:\n  servo.0: { acceleration: 300 }\n",
     .contains = {"panel.yaml:3:16:", "127", "panel.yaml:5:28:", "255"}},
    {.name = "ChannelKeysMustBeServosOfTheModel",
     .yaml = "driver: maestro\nmodel: micro6\nchannels:\n  servo.6: { speed: 1 }\n  led.1: { speed: 1 }\n",
     .contains = {"panel.yaml:4:3: error: devices.maestro.channels: unknown channel 'servo.6'; expected servo.0 .. servo.5 "
                  "(Micro Maestro 6)",
                  "panel.yaml:5:3: error: devices.maestro.channels: unknown channel 'led.1'"}},
    {.name = "UnknownKeysModelAndPollAreReportedWithWhatIsValid",
     .yaml = "driver: maestro\nmodel: mini13\npoll: 5ms\nchannels:\n  servo.0: { sped: 1 }\nprot: /dev/ttyACM0\n",
     .contains = {"panel.yaml:2:8: error: devices.maestro.model: unknown model 'mini13' (did you mean 'mini12'?); valid: "
                  "micro6, mini12, mini18, mini24",
                  "panel.yaml:3:7: error: devices.maestro.poll: expected a period from 10ms to 60s", "sped", "prot",
                  "did you mean 'port'"}},
};

PB_REFUSED_ENTRIES(Maestro, family, kRefusals);

}  // namespace
}  // namespace pb::maestro
