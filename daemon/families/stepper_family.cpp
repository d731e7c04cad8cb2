// driver: stepper, gauge steppers on step/dir lines of a GPIO chip.
#include "daemon/families/family_entries.hpp"
#include "drivers/stepper/stepper_driver.hpp"
#include "drivers/stepper/stepper_settings.hpp"

namespace pb::daemon {

DriverFamily stepper_family() {
  return typed_family<&stepper::parse_stepper_settings, &stepper::make_stepper_driver,
                      &chip_udev_rule<stepper::StepperSettings>>(
      stepper::stepper_keys(),
      "gauge steppers (X27.168 / Switec X25) on step/dir drivers (VID6606) over GPIO lines (libgpiod)",
      {.listing = &gpio_chip_listing()});
}

}  // namespace pb::daemon
