#pragma once
// Step/dir/enable as GPIO output lines (pb::gpio::OutputLines over libgpiod v1). The chip is
// opened once per opener and shared by the motors of a device.
#include <string>

#include "drivers/stepper/step_dir_pins.hpp"

namespace pb::stepper {

// An opener for motors on `chip` (gpiochip0, /dev/gpiochip0, 0 or a label). Lines are
// requested with consumer "panelbridge:<device>/<motor>", all low (coils off) at first.
PinsOpener gpio_pins_opener(std::string chip, std::string device);

}  // namespace pb::stepper
