#pragma once
// What is behind GpioChip: for the gpio family's own files, which request event lines with
// libgpiod directly. Other code uses gpio_chip.hpp only.
#include <sys/types.h>

#include <gpiod.hpp>

#include "drivers/gpio/gpio_chip.hpp"

namespace pb::gpio {

struct GpioChip::Impl {
  gpiod::chip chip;
  std::string name, label, path;
  unsigned num_lines = 0;
  dev_t rdev = 0;  // the device node's number when opened, to see the chip go away
};

inline const gpiod::chip& native(const GpioChip& c) { return c.impl()->chip; }

// errno of a libgpiod failure as text: "Device or resource busy".
std::string gpio_error_text(const std::exception& e);

}  // namespace pb::gpio
