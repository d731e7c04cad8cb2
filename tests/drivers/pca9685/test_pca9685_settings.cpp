// The YAML device entry of a PCA9685: what is accepted, and the messages for what is not.
#include "drivers/pca9685/pca9685_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::i2c {
namespace {

using Parsed = test::ParsedSettings<Pca9685Settings>;
Parsed parse(const std::string& yaml) { return test::parse_settings(yaml, "devices.servos", parse_pca9685_settings); }

bool has(const Parsed& p, const std::string& text) { return test::has_message(p, text); }

TEST(Pca9685Settings, FullEntry) {
  auto p = parse(
      "driver: pca9685\nbus: /dev/i2c-3\naddress: 0x41\nfrequency: 60\noscillator: 27000000\n"
      "output_drive: open_drain\ninvert: true\noutputs: [servo.4, servo.0..servo.2]\non_stop: release\n"
      "reconnect: { first_ms: 100, max_ms: 2000 }\n");
  ASSERT_TRUE(p.settings) << p.messages;
  const auto& s = *p.settings;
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
  auto p = parse("driver: pca9685\nbus: 1\n");
  ASSERT_TRUE(p.settings) << p.messages;
  const auto& s = *p.settings;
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

TEST(Pca9685Settings, BusIsRequired) {
  auto p = parse("driver: pca9685\naddress: 0x40\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "bus")) << p.messages;
}

TEST(Pca9685Settings, BusThatIsNeitherANodeNorANumber) {
  auto p = parse("driver: pca9685\nbus: i2c1\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:2:6: error: devices.servos.bus: expected an i2c-dev node like /dev/i2c-1 or its bus number (1), got 'i2c1'"))
      << p.messages;
}

TEST(Pca9685Settings, AddressOutsideThePcaRange) {
  auto p = parse("driver: pca9685\nbus: 1\naddress: 0x20\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:3:10: error: devices.servos.address: PCA9685 addresses are 0x40..0x7F")) << p.messages;
  EXPECT_TRUE(has(p, "got 0x20")) << p.messages;
}

TEST(Pca9685Settings, FrequencyOutOfRangeSaysWhichFit) {
  auto p = parse("driver: pca9685\nbus: 1\nfrequency: 2000\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:3:12: error: devices.servos.frequency: frequency 2000 Hz at oscillator 25000000 Hz is out "
                     "of range: PRE_SCALE must be 3..255, which allows 24..1743 Hz"))
      << p.messages;
  auto slow = parse("driver: pca9685\nbus: 1\nfrequency: 20\noscillator: 27000000\n");
  EXPECT_FALSE(slow.settings);
  EXPECT_TRUE(has(slow, "which allows 26..1883 Hz")) << slow.messages;
}

TEST(Pca9685Settings, BadChannelsNameWhatIsValid) {
  auto p = parse("driver: pca9685\nbus: 1\noutputs: [servo.0, servo.16, pwm.1, servo.5..servo.3, servo.0]\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:3:20: error: devices.servos.outputs: 'servo.16' is not a PCA9685 channel; valid: servo.0 .. "
                     "servo.15"))
      << p.messages;
  EXPECT_TRUE(has(p, "'pwm.1' is not a PCA9685 channel")) << p.messages;
  EXPECT_TRUE(has(p, "the range 'servo.5..servo.3' runs backwards")) << p.messages;
  EXPECT_TRUE(has(p, "servo.0 is listed twice")) << p.messages;
}

TEST(Pca9685Settings, UnknownKeysAreSuggested) {
  auto p = parse("driver: pca9685\nbus: 1\nfrequncy: 50\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "frequncy")) << p.messages;
  EXPECT_TRUE(has(p, "did you mean 'frequency'?")) << p.messages;
}

TEST(Pca9685Settings, ChoicesListTheirOptions) {
  auto p = parse("driver: pca9685\nbus: 1\noutput_drive: push_pull\non_stop: sleep\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "totem_pole")) << p.messages;
  EXPECT_TRUE(has(p, "open_drain")) << p.messages;
  EXPECT_TRUE(has(p, "release")) << p.messages;
}

TEST(Pca9685Settings, OscillatorRange) {
  auto p = parse("driver: pca9685\nbus: 1\noscillator: 100\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:3:13: error: devices.servos.oscillator")) << p.messages;
}

}  // namespace
}  // namespace pb::i2c
