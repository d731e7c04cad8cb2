#pragma once
// The three signals of a step/dir gauge driver (VID6606-style; A4988-style boards too), as the
// stepper driver's worker thread drives them. Two implementations: GPIO lines through
// libgpiod (gpio_step_dir_pins.hpp) and, in tests, a fake that counts steps.
// Used from one thread only (the device's worker). Failures throw std::runtime_error naming the
// chip and line.
#include <functional>
#include <memory>

#include "drivers/stepper/stepper_settings.hpp"

namespace pb::stepper {

class StepDirPins {
 public:
  virtual ~StepDirPins() = default;
  // up = away from the zero stop; the implementation applies the motor's `reverse`.
  virtual void set_dir(bool up) = 0;
  // One step: the step line high for at least 1 us (the VID6606's minimum pulse width), then
  // low. The dir level set before is held at least 1 us before the rising edge.
  virtual void step_pulse() = 0;
  // on = coils powered (the implementation applies `enable_active`); no-op without an enable line.
  virtual void set_enable(bool on) = 0;
};

// Opens one motor's pins (called on the worker thread, again after a failure). Throws
// std::runtime_error with a message naming the chip and the line.
using PinsOpener = std::function<std::unique_ptr<StepDirPins>(const MotorSettings& motor)>;

}  // namespace pb::stepper
