// The YAML device entry of a PCA9685: what is accepted, and the messages for what is not.
#include "drivers/pca9685/pca9685_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::i2c {
namespace {

const test::SettingsFamily family{"devices.servos", parse_pca9685_settings};

TEST(Pca9685Settings, FullEntry) {
  const auto s = family.accept(
      "driver: pca9685\nbus: /dev/i2c-3\naddress: 0x41\nfrequency: 60\noscillator: 27000000\n"
      "output_drive: open_drain\ninvert: true\noutputs: [servo.4, servo.0..servo.2]\non_stop: release\n"
      "reconnect: { first_ms: 100, max_ms: 2000 }\n");
  EXPECT_EQ(s.bus, "/dev/i2c-3");
  EXPECT_EQ(s.address, 0x41u);
  EXPECT_EQ(s.frequency_hz, 60);
  EXPECT_EQ(s.oscillator_hz, 27e6);
  EXPECT_EQ(s.prescale, 109u);  // 27e6 / (4096 x 60) = 109.86 -> 110 - 1
  EXPECT_FALSE(s.totem_pole);
  EXPECT_TRUE(s.invert);
  EXPECT_EQ(s.outputs, (std::vector<unsigned>{0, 1, 2, 4}));
  EXPECT_EQ(s.on_stop, StopAction::release);
  EXPECT_EQ(s.reconnect.first.count(), 100);
  EXPECT_EQ(s.reconnect.max.count(), 2000);
}

TEST(Pca9685Settings, DefaultsAndABusNumber) {
  const auto s = family.accept("driver: pca9685\nbus: 1\n");
  EXPECT_EQ(s.bus, "/dev/i2c-1");
  EXPECT_EQ(s.address, 0x40u);
  EXPECT_EQ(s.frequency_hz, 50);
  EXPECT_EQ(s.oscillator_hz, 25e6);
  EXPECT_EQ(s.prescale, 121u);
  EXPECT_TRUE(s.totem_pole);
  EXPECT_FALSE(s.invert);
  EXPECT_EQ(s.outputs.size(), 16u);
  EXPECT_EQ(s.outputs.back(), 15u);
  EXPECT_EQ(s.on_stop, StopAction::hold);
}

// Each entry refused, with the texts its messages must hold (the key, the line and column, what
// would be valid).
const std::vector<test::Refusal> kRefusals = {
    {.name = "BusIsRequired", .yaml = "driver: pca9685\naddress: 0x40\n", .contains = {"bus"}},
    {.name = "BusThatIsNeitherANodeNorANumber",
     .yaml = "driver: pca9685\nbus: i2c1\n",
     .contains = {"panel.yaml:2:6: error: devices.servos.bus: expected an i2c-dev node like /dev/i2c-1 or its bus number "
                  "(1), got 'i2c1'"}},
    {.name = "AddressOutsideThePcaRange",
     .yaml = "driver: pca9685\nbus: 1\naddress: 0x20\n",
     .contains = {"panel.yaml:3:10: error: devices.servos.address: PCA9685 addresses are 0x40..0x7F", "got 0x20"}},
    {.name = "FrequencyOutOfRangeSaysWhichFit",
     .yaml = "driver: pca9685\nbus: 1\nfrequency: 2000\n",
     .contains = {"panel.yaml:3:12: error: devices.servos.frequency: frequency 2000 Hz at oscillator 25000000 Hz is out "
                  "of range: PRE_SCALE must be 3..255, which allows 24..1743 Hz"}},
    {.name = "FrequencyRangeFollowsTheOscillator",
     .yaml = "driver: pca9685\nbus: 1\nfrequency: 20\noscillator: 27000000\n",
     .contains = {"which allows 26..1883 Hz"}},
    {.name = "BadChannelsNameWhatIsValid",
     .yaml = "driver: pca9685\nbus: 1\noutputs: [servo.0, servo.16, pwm.1, servo.5..servo.3, servo.0]\n",
     .contains = {"panel.yaml:3:20: error: devices.servos.outputs: 'servo.16' is not a PCA9685 channel; valid: servo.0 .. "
                  "servo.15",
                  "'pwm.1' is not a PCA9685 channel", "the range 'servo.5..servo.3' runs backwards",
                  "servo.0 is listed twice"}},
    {.name = "UnknownKeysAreSuggested",
     .yaml = "driver: pca9685\nbus: 1\nfrequncy: 50\n",
     .contains = {"frequncy", "did you mean 'frequency'?"}},
    {.name = "ChoicesListTheirOptions",
     .yaml = "driver: pca9685\nbus: 1\noutput_drive: push_pull\non_stop: sleep\n",
     .contains = {"totem_pole", "open_drain", "release"}},
    {.name = "OscillatorRange",
     .yaml = "driver: pca9685\nbus: 1\noscillator: 100\n",
     .contains = {"panel.yaml:3:13: error: devices.servos.oscillator"}},
};

PB_REFUSED_ENTRIES(Pca9685, family, kRefusals);

}  // namespace
}  // namespace pb::i2c
