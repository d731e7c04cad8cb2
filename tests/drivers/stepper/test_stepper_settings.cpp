// The YAML device entry of a stepper device: what is accepted, and the messages for what is not.
#include "drivers/stepper/stepper_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::stepper {
namespace {

using namespace std::chrono_literals;

using Parsed = test::ParsedSettings<StepperSettings>;
Parsed parse(const std::string& yaml) { return test::parse_settings(yaml, "devices.steppers", parse_stepper_settings); }

bool has(const Parsed& p, const std::string& text) { return test::has_message(p, text); }

TEST(StepperSettings, TheBriefsEntry) {
  auto p = parse(
      "driver: stepper\nchip: gpiochip0\nmotors:\n"
      "  asi: { step: 17, dir: 27, enable: 22, preset: x27.168 }\n"
      "  rpm: { step: 5, dir: 6, steps_per_degree: 3, range: 315, max_speed: 600, accel: 3000,\n"
      "         backlash: 0.5, home: at-start, idle_off: 1s, reverse: false, enable: GPIO13, enable_active: low }\n");
  ASSERT_TRUE(p.settings) << p.messages;
  const auto& s = *p.settings;
  EXPECT_EQ(s.chip, "gpiochip0");
  ASSERT_EQ(s.motors.size(), 2u);
  const auto& asi = s.motors[0];
  EXPECT_EQ(asi.name, "asi");
  EXPECT_EQ(asi.step, "17");
  EXPECT_EQ(asi.enable, "22");
  EXPECT_EQ(asi.range_steps(), 945);
  EXPECT_EQ(asi.home, HomeMode::at_start);
  EXPECT_FALSE(asi.idle_off);
  const auto m = asi.motion();
  EXPECT_DOUBLE_EQ(m.max_speed, 1500);
  EXPECT_DOUBLE_EQ(m.accel, 4500);
  EXPECT_DOUBLE_EQ(m.home_speed, 600);
  EXPECT_EQ(m.home_margin, 95);
  const auto& rpm = s.motors[1];
  EXPECT_DOUBLE_EQ(rpm.max_speed, 600);
  EXPECT_EQ(rpm.motion().backlash, 2);  // 0.5 degrees = 1.5 steps, rounded
  EXPECT_EQ(rpm.idle_off, 1s);
  EXPECT_TRUE(rpm.enable_active_low);
  EXPECT_EQ(rpm.enable, "GPIO13");
  EXPECT_FALSE(rpm.reverse);
}

TEST(StepperSettings, KeysBesideAPresetOverrideIt) {
  auto p = parse("chip: 0\nmotors:\n  a: { step: 1, dir: 2, preset: x25.168, range: 270, max_speed: 100, home: never }\n");
  ASSERT_TRUE(p.settings) << p.messages;
  const auto& a = p.settings->motors[0];
  EXPECT_EQ(a.range_steps(), 810);
  EXPECT_DOUBLE_EQ(a.max_speed, 100);
  EXPECT_DOUBLE_EQ(a.home_speed, 100);  // the preset's 200 capped at max_speed
  EXPECT_EQ(a.home, HomeMode::never);
}

TEST(StepperSettings, DegreesToStepsClampAndRound) {
  auto p = parse("chip: 0\nmotors:\n  a: { step: 1, dir: 2, preset: x27.168 }\n");
  ASSERT_TRUE(p.settings) << p.messages;
  const auto& a = p.settings->motors[0];
  EXPECT_EQ(a.to_steps(0), 0);
  EXPECT_EQ(a.to_steps(10.2), 31);
  EXPECT_EQ(a.to_steps(315), 945);
  EXPECT_EQ(a.to_steps(400), 945);
  EXPECT_EQ(a.to_steps(-5), 0);
}

TEST(StepperSettings, DurationsInSecondsOrMilliseconds) {
  auto p = parse("chip: 0\nmotors:\n  a: { step: 1, dir: 2, enable: 3, preset: x27.168, idle_off: 250ms }\n"
                 "  b: { step: 4, dir: 5, enable: 6, preset: x27.168, idle_off: 2.5 }\n");
  ASSERT_TRUE(p.settings) << p.messages;
  EXPECT_EQ(p.settings->motors[0].idle_off, 250ms);
  EXPECT_EQ(p.settings->motors[1].idle_off, 2500ms);
}

TEST(StepperSettings, WithoutPresetTheMechanicsAreRequired) {
  auto p = parse("chip: gpiochip0\nmotors:\n  rpm: { step: 5, dir: 6, range: 315 }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:3:")) << p.messages;
  EXPECT_TRUE(has(p, "devices.steppers.motors.rpm")) << p.messages;
  EXPECT_TRUE(has(p, "steps_per_degree")) << p.messages;
  EXPECT_TRUE(has(p, "max_speed")) << p.messages;
}

TEST(StepperSettings, UnknownPresetListsTheValidOnes) {
  auto p = parse("chip: gpiochip0\nmotors:\n  asi: { step: 17, dir: 27, preset: x27 }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:3:")) << p.messages;
  EXPECT_TRUE(has(p, "x27.168")) << p.messages;
  EXPECT_TRUE(has(p, "x25.168")) << p.messages;
}

TEST(StepperSettings, UnknownMotorKeySuggestsTheClosest) {
  auto p = parse("chip: gpiochip0\nmotors:\n  asi: { step: 17, dir: 27, preset: x27.168, backlsh: 1 }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "unknown key 'backlsh' (did you mean 'backlash'?)")) << p.messages;
  EXPECT_TRUE(has(p, "idle_off")) << p.messages;  // every key is among the valid ones
}

TEST(StepperSettings, ALineUsedTwiceNamesBothMotors) {
  auto p = parse("chip: gpiochip0\nmotors:\n  asi: { step: 17, dir: 27, preset: x27.168 }\n"
                 "  rpm: { step: 5, dir: 17, preset: x27.168 }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "panel.yaml:4:")) << p.messages;
  EXPECT_TRUE(has(p, "rpm.dir: line 17 is already used by asi.step")) << p.messages;
}

TEST(StepperSettings, IdleOffNeedsAnEnableLine) {
  auto p = parse("chip: gpiochip0\nmotors:\n  asi: { step: 17, dir: 27, preset: x27.168, idle_off: 1s }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "idle_off")) << p.messages;
  EXPECT_TRUE(has(p, "enable")) << p.messages;
}

TEST(StepperSettings, BadValuesSayWhatIsValid) {
  auto p = parse("chip: gpiochip0\nmotors:\n  a: { step: 1, dir: 2, enable: 3, preset: x27.168, idle_off: soon, home: always }\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "expected a duration such as 1s, 500ms")) << p.messages;
  EXPECT_TRUE(has(p, "at-start")) << p.messages;
  EXPECT_TRUE(has(p, "never")) << p.messages;
}

TEST(StepperSettings, ChipAndMotorsAreRequired) {
  auto p = parse("driver: stepper\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "chip")) << p.messages;
  EXPECT_TRUE(has(p, "motors")) << p.messages;
  p = parse("chip: 0\nmotors: {}\n");
  EXPECT_FALSE(p.settings);
  EXPECT_TRUE(has(p, "at least one motor")) << p.messages;
}

}  // namespace
}  // namespace pb::stepper
