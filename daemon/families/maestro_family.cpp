// driver: maestro, a Pololu Maestro servo controller (serial command port or native USB).
#include "daemon/families/family_entries.hpp"
#include "drivers/maestro/maestro_driver.hpp"
#include "drivers/maestro/maestro_settings.hpp"

namespace pb::daemon {

namespace {
std::string maestro_rule(const std::any& settings) {
  const auto& m = std::any_cast<const maestro::MaestroSettings&>(settings);
  if (m.port) return tty_udev_rule(*m.port);
  // Native USB: libusb opens /dev/bus/usb/BBB/DDD.
  std::string rule = "SUBSYSTEM==\"usb\", ENV{DEVTYPE}==\"usb_device\", ATTR{idVendor}==\"1ffb\"";
  if (m.serial && udev_safe(*m.serial)) rule += ", ATTR{serial}==\"" + *m.serial + "\"";
  return rule;
}
}  // namespace

const DriverFamily& maestro_family() {
  static const DriverFamily f{
      .name = "maestro",
      .summary = "Pololu Maestro servo controller: serial command port (compact/Pololu protocol) or native USB (libusb)",
      .keys = &maestro::maestro_keys(),
      .parse = [](config::MapReader& r) -> std::optional<std::any> {
        if (auto s = maestro::parse_maestro_settings(r)) return std::any(std::move(*s));
        return std::nullopt;
      },
      .create = [](const std::string& device, const std::any& settings, const DriverContext&) {
        return maestro::make_maestro_driver(device, std::any_cast<const maestro::MaestroSettings&>(settings));
      },
      .udev_rules = maestro_rule,
      .listing = &serial_port_listing(),
  };
  return f;
}

}  // namespace pb::daemon
