// driver: modbus, Modbus RTU or TCP I/O modules (libmodbus).
#include "daemon/families/family_entries.hpp"
#include "drivers/modbus/modbus_driver.hpp"
#include "drivers/modbus/settings.hpp"

namespace pb::daemon {

namespace {
std::string modbus_rule(const modbus::ModbusSettings& s) {
  if (const auto* rtu = std::get_if<modbus::RtuBus>(&s.bus)) return tty_udev_rule(rtu->port);
  return "# Modbus TCP: a network peer, no device node";
}
}  // namespace

DriverFamily modbus_family() {
  return typed_family<&modbus::parse_modbus_settings, &modbus::make_modbus_driver, &modbus_rule>(
      modbus::modbus_keys(), "Modbus RTU or TCP I/O modules (libmodbus, one worker thread per bus)",
      {.listing = &serial_port_listing()});
}

}  // namespace pb::daemon
