// driver: gpio, the lines of one GPIO chip (libgpiod v1).
#include "daemon/families/family_entries.hpp"
#include "drivers/gpio/gpio_driver.hpp"
#include "drivers/gpio/gpio_settings.hpp"

namespace pb::daemon {

const DriverFamily& gpio_family() {
  static const DriverFamily f{
      .name = "gpio",
      .summary = "GPIO lines of one chip (libgpiod): debounced inputs, key matrices, outputs (event fds in the loop)",
      .keys = &gpio::gpio_keys(),
      .parse = [](config::MapReader& r) -> std::optional<std::any> {
        if (auto s = gpio::parse_gpio_settings(r)) return std::any(std::move(*s));
        return std::nullopt;
      },
      .create = [](const std::string& device, const std::any& settings, const DriverContext& ctx) {
        return gpio::make_gpio_driver(device, std::any_cast<const gpio::GpioSettings&>(settings), ctx.memory);
      },
      .udev_rules = [](const std::any& settings) {
        return gpio_udev_rule(std::any_cast<const gpio::GpioSettings&>(settings).chip);
      },
      .listing = &gpio_chip_listing(),
  };
  return f;
}

}  // namespace pb::daemon
