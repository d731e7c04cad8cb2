// `panelbridge udev-rules --config FILE`: udev rules for exactly the devices a panel names,
// so the service's group can open them and a user never writes rules by hand.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "daemon/commands.hpp"
#include "daemon/driver_registry.hpp"
#include "daemon/udev_rules.hpp"
#include "drivers/hid/hid_settings.hpp"
#include "drivers/modbus/settings.hpp"

namespace pb::daemon {

namespace {

std::string hex4(std::uint16_t v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04x", v);
  return buf;
}

// A udev match value: quotes and backslashes are not allowed inside.
bool udev_safe(const std::string& s) { return s.find_first_of("\"\\\n") == std::string::npos; }

}  // namespace

std::string udev_rules_for(const config::PanelConfig& panel, const std::vector<ParsedDevice>& devices,
                           const std::string& group) {
  std::string out = "# udev rules for panel " + panel.panel + " (" + panel.file +
                    "), made by panelbridge udev-rules.\n"
                    "# Install: panelbridge udev-rules --config FILE > /etc/udev/rules.d/61-panelbridge-" +
                    panel.panel + ".rules && udevadm control --reload && udevadm trigger\n";
  const std::string grant = ", GROUP=\"" + group + "\", MODE=\"0660\"\n";
  for (const auto& d : devices) {
    const std::string head = "# device " + d.spec->name + " (" + d.family->name + ")\n";
    if (d.family->name == "hid") {
      const auto& m = std::any_cast<const hid::HidSettings&>(d.settings).match;
      std::string rule = "SUBSYSTEM==\"hidraw\"";
      if (m.vid) rule += ", ATTRS{idVendor}==\"" + hex4(*m.vid) + "\"";
      if (m.pid) rule += ", ATTRS{idProduct}==\"" + hex4(*m.pid) + "\"";
      if (m.serial && udev_safe(*m.serial)) rule += ", ATTRS{serial}==\"" + *m.serial + "\"";
      if (m.path) rule += ", KERNEL==\"" + std::filesystem::path(*m.path).filename().string() + "\"";
      out += head + rule + grant;
    } else if (d.family->name == "modbus") {
      const auto& s = std::any_cast<const modbus::ModbusSettings&>(d.settings);
      if (const auto* rtu = std::get_if<modbus::RtuBus>(&s.bus)) {
        const std::filesystem::path p(rtu->port);
        // /dev/ttyUSB0 is matched by its kernel name; a /dev/serial/by-id/... link by the link.
        if (p.parent_path() == "/dev") out += head + "SUBSYSTEM==\"tty\", KERNEL==\"" + p.filename().string() + "\"" + grant;
        else out += head + "SUBSYSTEM==\"tty\", SYMLINK==\"" + p.lexically_relative("/dev").string() + "\"" + grant;
      } else {
        out += head + "# Modbus TCP: a network peer, no device node\n";
      }
    } else {
      out += head + "# no device node (simulated)\n";
    }
  }
  return out;
}

int run_udev_rules(const UdevRulesArgs& args) {
  Diagnostics diags;
  auto panel = config::load_panel(args.config, diags);
  std::vector<ParsedDevice> devices;
  if (panel) devices = parse_devices(*panel, diags);
  std::cerr << diags.format();
  if (!panel || diags.has_errors()) return 2;
  std::cout << udev_rules_for(*panel, devices, args.group);
  return 0;
}

}  // namespace pb::daemon
