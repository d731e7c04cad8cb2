// driver: stepper, gauge steppers on step/dir lines of a GPIO chip.
#include "daemon/families/family_entries.hpp"
#include "drivers/stepper/stepper_driver.hpp"
#include "drivers/stepper/stepper_settings.hpp"

namespace pb::daemon {

const DriverFamily& stepper_family() {
  static const DriverFamily f{
      .name = "stepper",
      .summary = "gauge steppers (X27.168 / Switec X25) on step/dir drivers (VID6606) over GPIO lines (libgpiod)",
      .keys = &stepper::stepper_keys(),
      .parse = [](config::MapReader& r) -> std::optional<std::any> {
        if (auto s = stepper::parse_stepper_settings(r)) return std::any(std::move(*s));
        return std::nullopt;
      },
      .create = [](const std::string& device, const std::any& settings, const DriverContext& ctx) {
        return stepper::make_stepper_driver(device, std::any_cast<const stepper::StepperSettings&>(settings), ctx.memory);
      },
      .udev_rules = [](const std::any& settings) {
        return gpio_udev_rule(std::any_cast<const stepper::StepperSettings&>(settings).chip);
      },
      .listing = &gpio_chip_listing(),
  };
  return f;
}

}  // namespace pb::daemon
