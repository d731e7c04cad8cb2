#include "daemon/families/families.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>

#include "daemon/families/device_discovery.hpp"
#include "daemon/families/family_entries.hpp"

namespace pb::daemon {

const std::vector<DriverFamily>& driver_families() {
  static const std::vector<DriverFamily> families = {sim_family(),     hid_family(),     modbus_family(),
                                                     can_family(),     gpio_family(),    maestro_family(),
                                                     pca9685_family(), stepper_family(), mobiflight_family()};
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
    config::MapReader reader(d.settings, panel.file, diags, "devices." + d.name, family->keys);
    if (auto settings = family->parse(reader)) out.push_back({&d, family, std::move(*settings)});
  }
  return out;
}

std::unique_ptr<drivers::Driver> create_driver(const ParsedDevice& device, const DriverContext& context,
                                               Diagnostics& diags) {
  try {
    return device.family->create(device.spec->name, device.settings, context);
  } catch (const std::exception& e) {
    diags.error(device.spec->pos, e.what());
    return nullptr;
  }
}

// ---- what several families share ----

std::string hex4(std::uint16_t v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04x", v);
  return buf;
}

bool udev_safe(const std::string& s) { return s.find_first_of("\"\\\n") == std::string::npos; }

std::string tty_udev_rule(const std::string& port) {
  const std::filesystem::path p(port);
  if (p.parent_path() == "/dev") return "SUBSYSTEM==\"tty\", KERNEL==\"" + p.filename().string() + "\"";
  return "SUBSYSTEM==\"tty\", SYMLINK==\"" + p.lexically_relative("/dev").string() + "\"";
}

std::string gpio_udev_rule(const std::string& chip) {
  std::string name = std::filesystem::path(chip).filename().string();
  if (!name.empty() && name.find_first_not_of("0123456789") == std::string::npos) name = "gpiochip" + name;
  if (name.rfind("gpiochip", 0) == 0 && name.size() > 8 && name.find_first_not_of("0123456789", 8) == std::string::npos)
    return "SUBSYSTEM==\"gpio\", KERNEL==\"" + name + "\"";
  return "# chip '" + chip + "' is a label: udev cannot match it, so every GPIO chip\n"
         "SUBSYSTEM==\"gpio\", KERNEL==\"gpiochip[0-9]*\"";
}

const DeviceListing& serial_port_listing() {
  static const DeviceListing l{[](bool) {
    return found_section("Serial ports", "serial", discover_serial_ports(),
                         "none found (USB serial adapters appear as /dev/ttyUSB*, Maestros as /dev/ttyACM*)");
  }};
  return l;
}

const DeviceListing& gpio_chip_listing() {
  static const DeviceListing l{[](bool) { return found_section("GPIO chips", "gpio", discover_gpio_chips(), "none found"); }};
  return l;
}

}  // namespace pb::daemon
