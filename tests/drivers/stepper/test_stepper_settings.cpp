// The YAML device entry of a stepper device: what is accepted, and the messages for what is not.
#include "drivers/stepper/stepper_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::stepper {
namespace {

using namespace std::chrono_literals;

const test::SettingsFamily family{"devices.steppers", parse_stepper_settings};

TEST(StepperSettings, TheBriefsEntry) {
  const auto s = family.accept(
      "driver: stepper\nchip: gpiochip0\nmotors:\n"
      "  asi: { step: 17, dir: 27, enable: 22, preset: x27.168 }\n"
      "  rpm: { step: 5, dir: 6, steps_per_degree: 3, range: 315, max_speed: 600, accel: 3000,\n"
      "         backlash: 0.5, home: at-start, idle_off: 1s, reverse: false, enable: GPIO13, enable_active: low }\n");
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
  const auto s = family.accept("chip: 0\nmotors:\n  a: { step: 1, dir: 2, preset: x25.168, range: 270, max_speed: 100, home: never }\n");
  const auto& a = s.motors[0];
  EXPECT_EQ(a.range_steps(), 810);
  EXPECT_DOUBLE_EQ(a.max_speed, 100);
  EXPECT_DOUBLE_EQ(a.home_speed, 100);  // the preset's 200 capped at max_speed
  EXPECT_EQ(a.home, HomeMode::never);
}

TEST(StepperSettings, DegreesToStepsClampAndRound) {
  const auto s = family.accept("chip: 0\nmotors:\n  a: { step: 1, dir: 2, preset: x27.168 }\n");
  const auto& a = s.motors[0];
  EXPECT_EQ(a.to_steps(0), 0);
  EXPECT_EQ(a.to_steps(10.2), 31);
  EXPECT_EQ(a.to_steps(315), 945);
  EXPECT_EQ(a.to_steps(400), 945);
  EXPECT_EQ(a.to_steps(-5), 0);
}

TEST(StepperSettings, DurationsInSecondsOrMilliseconds) {
  const auto s = family.accept(
      "chip: 0\nmotors:\n  a: { step: 1, dir: 2, enable: 3, preset: x27.168, idle_off: 250ms }\n"
      "  b: { step: 4, dir: 5, enable: 6, preset: x27.168, idle_off: 2.5 }\n");
  EXPECT_EQ(s.motors[0].idle_off, 250ms);
  EXPECT_EQ(s.motors[1].idle_off, 2500ms);
}

// Each entry refused, with the texts its messages must hold.
const std::vector<test::Refusal> kRefusals = {
    {.name = "WithoutPresetTheMechanicsAreRequired",
     .yaml = "chip: gpiochip0\nmotors:\n  rpm: { step: 5, dir: 6, range: 315 }\n",
     .contains = {"panel.yaml:3:", "devices.steppers.motors.rpm", "steps_per_degree", "max_speed"}},
    {.name = "UnknownPresetListsTheValidOnes",
     .yaml = "chip: gpiochip0\nmotors:\n  asi: { step: 17, dir: 27, preset: x27 }\n",
     .contains = {"panel.yaml:3:", "x27.168", "x25.168"}},
    {.name = "UnknownMotorKeySuggestsTheClosest",
     .yaml = "chip: gpiochip0\nmotors:\n  asi: { step: 17, dir: 27, preset: x27.168, backlsh: 1 }\n",
     .contains = {"unknown key 'backlsh' (did you mean 'backlash'?)",
                  "idle_off"}},  // every key is among the valid ones
    {.name = "ALineUsedTwiceNamesBothMotors",
     .yaml = "chip: gpiochip0\nmotors:\n  asi: { step: 17, dir: 27, preset: x27.168 }\n"
             "  rpm: { step: 5, dir: 17, preset: x27.168 }\n",
     .contains = {"panel.yaml:4:", "rpm.dir: line 17 is already used by asi.step"}},
    {.name = "IdleOffNeedsAnEnableLine",
     .yaml = "chip: gpiochip0\nmotors:\n  asi: { step: 17, dir: 27, preset: x27.168, idle_off: 1s }\n",
     .contains = {"idle_off", "enable"}},
    {.name = "BadValuesSayWhatIsValid",
     .yaml = "chip: gpiochip0\nmotors:\n  a: { step: 1, dir: 2, enable: 3, preset: x27.168, idle_off: soon, home: always }\n",
     .contains = {"expected a duration such as 1s, 500ms", "at-start", "never"}},
    {.name = "ChipAndMotorsAreRequired", .yaml = "driver: stepper\n", .contains = {"chip", "motors"}},
    {.name = "AtLeastOneMotorIsRequired", .yaml = "chip: 0\nmotors: {}\n", .contains = {"at least one motor"}},
};

PB_REFUSED_ENTRIES(Stepper, family, kRefusals);

}  // namespace
}  // namespace pb::stepper
