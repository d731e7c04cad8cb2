// driver: gpio, the lines of one GPIO chip (libgpiod v1).
#include "daemon/families/family_entries.hpp"
#include "drivers/gpio/gpio_driver.hpp"
#include "drivers/gpio/gpio_settings.hpp"

namespace pb::daemon {

DriverFamily gpio_family() {
  return typed_family<&gpio::parse_gpio_settings, &gpio::make_gpio_driver, &chip_udev_rule<gpio::GpioSettings>>(
      gpio::gpio_keys(),
      "GPIO lines of one chip (libgpiod): debounced inputs, key matrices, outputs (event fds in the loop)",
      {.listing = &gpio_chip_listing()});
}

}  // namespace pb::daemon
