// `panelbridge udev-rules --config FILE`: udev rules for exactly the devices a panel names,
// so the service's group can open them and a user never writes rules by hand.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "daemon/commands.hpp"
#include "daemon/driver_registry.hpp"
#include "daemon/udev_rules.hpp"
#include "drivers/gpio/gpio_settings.hpp"
#include "drivers/hid/hid_settings.hpp"
#include "drivers/i2c/pca9685_settings.hpp"
#include "drivers/maestro/maestro_settings.hpp"
#include "drivers/mobiflight/mobiflight_settings.hpp"
#include "drivers/modbus/settings.hpp"
#include "drivers/stepper/stepper_settings.hpp"

namespace pb::daemon {

namespace {

std::string hex4(std::uint16_t v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04x", v);
  return buf;
}

// A udev match value: quotes and backslashes are not allowed inside.
bool udev_safe(const std::string& s) { return s.find_first_of("\"\\\n") == std::string::npos; }

// A serial port: /dev/ttyUSB0 by its kernel name, a /dev/serial/by-id/... link by the link.
std::string tty_rule(const std::string& port) {
  const std::filesystem::path p(port);
  if (p.parent_path() == "/dev") return "SUBSYSTEM==\"tty\", KERNEL==\"" + p.filename().string() + "\"";
  return "SUBSYSTEM==\"tty\", SYMLINK==\"" + p.lexically_relative("/dev").string() + "\"";
}

// gpiochip0, /dev/gpiochip0 or 0 name one node; a label (pinctrl-bcm2835) is not a udev
// attribute of the character device, so it gets every chip, said in a comment.
std::string gpio_rule(const std::string& chip) {
  std::string name = std::filesystem::path(chip).filename().string();
  if (!name.empty() && name.find_first_not_of("0123456789") == std::string::npos) name = "gpiochip" + name;
  if (name.rfind("gpiochip", 0) == 0 && name.size() > 8 && name.find_first_not_of("0123456789", 8) == std::string::npos)
    return "SUBSYSTEM==\"gpio\", KERNEL==\"" + name + "\"";
  return "# chip '" + chip + "' is a label: udev cannot match it, so every GPIO chip\n"
         "SUBSYSTEM==\"gpio\", KERNEL==\"gpiochip[0-9]*\"";
}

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
      if (const auto* rtu = std::get_if<modbus::RtuBus>(&s.bus)) out += head + tty_rule(rtu->port) + grant;
      else out += head + "# Modbus TCP: a network peer, no device node\n";
    } else if (d.family->name == "gpio") {
      out += head + gpio_rule(std::any_cast<const gpio::GpioSettings&>(d.settings).chip) + grant;
    } else if (d.family->name == "stepper") {
      out += head + gpio_rule(std::any_cast<const stepper::StepperSettings&>(d.settings).chip) + grant;
    } else if (d.family->name == "pca9685") {
      const auto& bus = std::any_cast<const i2c::Pca9685Settings&>(d.settings).bus;
      out += head + "SUBSYSTEM==\"i2c-dev\", KERNEL==\"" + std::filesystem::path(bus).filename().string() + "\"" + grant;
    } else if (d.family->name == "maestro") {
      const auto& m = std::any_cast<const maestro::MaestroSettings&>(d.settings);
      if (m.port) {
        out += head + tty_rule(*m.port) + grant;
      } else {  // native USB: libusb opens /dev/bus/usb/BBB/DDD
        std::string rule = "SUBSYSTEM==\"usb\", ENV{DEVTYPE}==\"usb_device\", ATTR{idVendor}==\"1ffb\"";
        if (m.serial && udev_safe(*m.serial)) rule += ", ATTR{serial}==\"" + *m.serial + "\"";
        out += head + rule + grant;
      }
    } else if (d.family->name == "mobiflight") {
      const auto& m = std::any_cast<const mobiflight::MobiFlightSettings&>(d.settings);
      if (m.port) {
        out += head + tty_rule(*m.port) + grant;
      } else {  // match: { serial }: the board is found among the USB serial ports of its vendors
        out += head + "# match: the board may be behind any Arduino, CH340, Pro Micro or Pico serial port\n";
        for (const char* vid : {"2341", "2a03", "1a86", "1b4f", "2e8a"})
          out += std::string("SUBSYSTEM==\"tty\", ATTRS{idVendor}==\"") + vid + "\"" + grant;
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
