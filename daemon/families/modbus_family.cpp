// driver: modbus, Modbus RTU or TCP I/O modules (libmodbus).
#include "daemon/families/family_entries.hpp"
#include "drivers/modbus/modbus_driver.hpp"
#include "drivers/modbus/settings.hpp"

namespace pb::daemon {

const DriverFamily& modbus_family() {
  static const DriverFamily f{
      .name = "modbus",
      .summary = "Modbus RTU or TCP I/O modules (libmodbus, one worker thread per bus)",
      .keys = &modbus::modbus_keys(),
      .parse = [](config::MapReader& r) -> std::optional<std::any> {
        if (auto s = modbus::parse_modbus_settings(r)) return std::any(std::move(*s));
        return std::nullopt;
      },
      .create = [](const std::string& device, const std::any& settings, const DriverContext&) {
        return modbus::make_modbus_driver(device, std::any_cast<const modbus::ModbusSettings&>(settings));
      },
      .udev_rules = [](const std::any& settings) {
        const auto& s = std::any_cast<const modbus::ModbusSettings&>(settings);
        if (const auto* rtu = std::get_if<modbus::RtuBus>(&s.bus)) return tty_udev_rule(rtu->port);
        return std::string("# Modbus TCP: a network peer, no device node");
      },
      .listing = &serial_port_listing(),
  };
  return f;
}

}  // namespace pb::daemon
