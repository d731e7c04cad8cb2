// driver: maestro, a Pololu Maestro servo controller (serial command port or native USB).
#include "daemon/families/family_entries.hpp"
#include "drivers/maestro/maestro_driver.hpp"
#include "drivers/maestro/maestro_settings.hpp"

namespace pb::daemon {

namespace {
std::string maestro_rule(const maestro::MaestroSettings& m) {
  if (m.port) return tty_udev_rule(*m.port);
  // Native USB: libusb opens /dev/bus/usb/BBB/DDD.
  std::string rule = "SUBSYSTEM==\"usb\", ENV{DEVTYPE}==\"usb_device\", ATTR{idVendor}==\"1ffb\"";
  if (m.serial && udev_safe(*m.serial)) rule += ", ATTR{serial}==\"" + *m.serial + "\"";
  return rule;
}
}  // namespace

DriverFamily maestro_family() {
  return typed_family<&maestro::parse_maestro_settings, &maestro::make_maestro_driver, &maestro_rule>(
      maestro::maestro_keys(),
      "Pololu Maestro servo controller: serial command port (compact/Pololu protocol) or native USB (libusb)",
      {.listing = &serial_port_listing()});
}

}  // namespace pb::daemon
