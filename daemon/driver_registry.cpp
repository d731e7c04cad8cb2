#include "daemon/driver_registry.hpp"

#include "drivers/can/can_driver.hpp"
#include "drivers/can/can_settings.hpp"
#include "drivers/hid/hid_driver.hpp"
#include "drivers/hid/hid_settings.hpp"
#include "drivers/modbus/modbus_driver.hpp"
#include "drivers/modbus/settings.hpp"
#include "drivers/sim/sim_driver.hpp"

namespace pb::daemon {

const std::vector<DriverFamily>& driver_families() {
  static const std::vector<DriverFamily> families = {
      {"sim", "simulated device: generated or replayed inputs, recorded outputs, fault injection",
       [](config::MapReader& r) -> std::optional<std::any> {
         if (auto s = sim::parse_sim_settings(r)) return std::any(std::move(*s));
         return std::nullopt;
       },
       [](const std::string& device, const std::any& settings, const DriverContext& ctx) {
         return std::make_unique<sim::SimDriver>(device, std::any_cast<const sim::SimSettings&>(settings),
                                                 sim::SimContext{ctx.epoch, ctx.recorder});
       }},
      {"hid", "USB HID device (joystick, throttle, switch panel) through Linux hidraw",
       [](config::MapReader& r) -> std::optional<std::any> {
         if (auto s = hid::parse_hid_settings(r)) return std::any(std::move(*s));
         return std::nullopt;
       },
       [](const std::string& device, const std::any& settings, const DriverContext&) {
         return hid::make_hid_driver(device, std::any_cast<const hid::HidSettings&>(settings));
       }},
      {"modbus", "Modbus RTU or TCP I/O modules (libmodbus, one worker thread per bus)",
       [](config::MapReader& r) -> std::optional<std::any> {
         if (auto s = modbus::parse_modbus_settings(r)) return std::any(std::move(*s));
         return std::nullopt;
       },
       [](const std::string& device, const std::any& settings, const DriverContext&) {
         return modbus::make_modbus_driver(device, std::any_cast<const modbus::ModbusSettings&>(settings));
       }},
      {"can", "SocketCAN interface: DBC-style signals and the CANaerospace profile (raw socket in the loop)",
       [](config::MapReader& r) -> std::optional<std::any> {
         if (auto s = can::parse_can_settings(r)) return std::any(std::move(*s));
         return std::nullopt;
       },
       [](const std::string& device, const std::any& settings, const DriverContext&) {
         return can::make_can_driver(device, std::any_cast<const can::CanSettings&>(settings));
       }},
  };
  return families;
}

const DriverFamily* find_driver_family(std::string_view name) {
  for (const auto& f : driver_families())
    if (f.name == name) return &f;
  return nullptr;
}

std::vector<ParsedDevice> parse_devices(const config::PanelConfig& panel, Diagnostics& diags) {
  std::vector<ParsedDevice> out;
  std::vector<std::string> names;
  for (const auto& f : driver_families()) names.push_back(f.name);
  for (const auto& d : panel.devices) {
    const auto* family = find_driver_family(d.driver);
    if (!family) {
      std::string valid;
      for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
      diags.error(config::pos_of(d.settings["driver"], panel.file),
                  "devices." + d.name + ".driver: unknown driver '" + d.driver + "'" +
                      config::did_you_mean(d.driver, names) + "; valid: " + valid);
      continue;
    }
    config::MapReader reader(d.settings, panel.file, diags, "devices." + d.name);
    reader.allow({"driver"});
    if (auto settings = family->parse(reader)) out.push_back({&d, family, std::move(*settings)});
  }
  return out;
}

}  // namespace pb::daemon
