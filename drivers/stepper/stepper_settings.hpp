#pragma once
// The typed settings of one `driver: stepper` device entry in the panel YAML: gauge steppers
// (X27.168 / Switec X25 class) on step/dir drivers (VID6606-style) wired to GPIO lines.
//
//   devices:
//     steppers:
//       driver: stepper
//       chip: gpiochip0        # gpiochipN, /dev/gpiochipN, N, or the chip's label (required)
//       motors:                # each motor is an output channel named by its key
//         asi: { step: 17, dir: 27, enable: 22, preset: x27.168 }
//         rpm: { step: 5, dir: 6, steps_per_degree: 3, range: 315, max_speed: 600, accel: 3000,
//                backlash: 0.5, home: at-start, idle_off: 1s, reverse: false }
//
// Motor keys (units are the needle's degrees; the channel takes degrees 0..range):
//   step, dir        line offsets (17) or line names ("GPIO17") on `chip` (required)
//   enable           the coils' enable line (optional; needed for idle_off and release)
//   enable_active    high | low: the level that powers the coils (default high; A4988-style
//                    /ENABLE is low)
//   preset           x27.168 | x25.168: steps_per_degree 3, range 315, max_speed 500,
//                    accel 1500, home_speed 200; keys given beside it override it
//   steps_per_degree steps per degree of needle travel (without preset: required)
//   range            degrees from the zero stop to full scale (without preset: required)
//   max_speed        degrees/s (without preset: required)
//   accel            degrees/s^2 (without preset: required)
//   home_speed       degrees/s while homing (default 200 or max_speed if lower)
//   backlash         degrees of gear slack taken up on each reversal (default 0)
//   home             at-start | never: at-start drives against the zero stop when no position
//                    is remembered from before a reload; never trusts the needle is at 0
//   idle_off         coils off this long after the last step: 1s, 500ms, or seconds as a
//                    number (default: coils stay on)
//   reverse          true: the dir line is inverted (motor wired the other way)
// Lines are unique within the device: one used twice is an error naming both motors.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "io/stepper_motion.hpp"
#include "config/reconnect_setting.hpp"

namespace pb::config {
class MapReader;
struct KeyTable;
}

namespace pb::stepper {

enum class HomeMode : std::uint8_t { at_start, never };

struct MotorSettings {
  std::string name;
  std::string step, dir;
  std::optional<std::string> enable;
  bool enable_active_low = false;
  double steps_per_degree = 3;
  double range = 315;        // degrees
  double max_speed = 500;    // degrees/s
  double accel = 1500;       // degrees/s^2
  double home_speed = 200;   // degrees/s
  double backlash = 0;       // degrees
  HomeMode home = HomeMode::at_start;
  std::optional<std::chrono::nanoseconds> idle_off;
  bool reverse = false;

  int range_steps() const;
  // Degrees (clamped to 0..range) to a step position.
  int to_steps(double degrees) const;
  // The planner's parameters in steps; homing goes 10% of the range past it.
  StepperParams motion() const;
};

struct StepperSettings {
  std::string chip;
  std::vector<MotorSettings> motors;
  config::Reconnect reconnect;  // reopening the lines after the chip went away
};

// Reads the device's mapping (driver: stepper already chosen).
// The keys of a `driver: stepper` device (config/section_keys.hpp).
const config::KeyTable& stepper_keys();
std::optional<StepperSettings> parse_stepper_settings(config::MapReader& device);

}  // namespace pb::stepper
