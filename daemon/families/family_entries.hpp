#pragma once
// Each family's entry (daemon/families/<family>_family.cpp), and what several of them share:
// the udev matches of serial ports and GPIO chips, and the listings of serial ports and GPIO
// chips. Internal to daemon/families.
#include <string>

#include "daemon/families/families.hpp"

namespace pb::daemon {

const DriverFamily& sim_family();
const DriverFamily& hid_family();
const DriverFamily& modbus_family();
const DriverFamily& can_family();
const DriverFamily& gpio_family();
const DriverFamily& maestro_family();
const DriverFamily& pca9685_family();
const DriverFamily& stepper_family();
const DriverFamily& mobiflight_family();

// A serial port: /dev/ttyUSB0 by its kernel name, a /dev/serial/by-id/... link by the link.
std::string tty_udev_rule(const std::string& port);
// gpiochip0, /dev/gpiochip0 or 0 name one node; a label (pinctrl-bcm2835) is not a udev
// attribute of the character device, so it gets every chip, said in a comment.
std::string gpio_udev_rule(const std::string& chip);
// A udev match value: quotes and backslashes are not allowed inside.
bool udev_safe(const std::string& s);
std::string hex4(std::uint16_t v);

// `devices` sections several families share.
const DeviceListing& serial_port_listing();  // Maestros, Modbus RTU adapters
const DeviceListing& gpio_chip_listing();    // gpio, stepper

}  // namespace pb::daemon
