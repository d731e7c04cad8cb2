#pragma once
// What `panelbridge devices` finds besides HID: serial ports (Modbus RTU adapters, Pololu
// Maestros), I2C buses (PCA9685 boards), CAN interfaces and GPIO chips, each with the panel
// file lines that would name it. Read from sysfs and /dev only (nothing is opened for
// writing, no bus is scanned: probing an I2C address can upset a device). The roots are
// parameters so tests point them at a tree they build.
#include <string>
#include <vector>

#include "drivers/hid/hid_enumeration.hpp"

namespace pb::daemon {

struct FoundDevice {
  std::string path;         // /dev/ttyACM0, /dev/i2c-1, can0, /dev/gpiochip0
  std::string description;  // what the kernel says it is
  // The device's settings as a flow mapping that passes `check` when pasted under `devices:`
  // after a name: "{ driver: maestro, port: \"/dev/serial/by-id/...\" }". Where the family
  // needs a channel to be valid (Modbus, GPIO), one placeholder channel to rename.
  std::string suggestion;
  std::string port;         // serial ports: the /dev/serial/by-id link when there is one, else path
  std::string usb_vendor;   // serial ports on USB: idVendor ("2341")
};

// `{ driver: hid, match: { vid: 0x2341, pid: 0x8037, serial: "...", interface: 2 } }`: ids in
// hex as lsusb prints them, serial and interface when the device has them.
std::string hid_snippet(const hid::HidDeviceInfo& d);

// A path or name as a YAML double-quoted scalar (safe inside { }, whatever it holds).
std::string yaml_quoted(const std::string& s);

// USB vendors of the boards the MobiFlight firmware runs on (Arduino, QinHeng CH340 clones,
// SparkFun Pro Micro, Raspberry Pi Pico): the serial ports `devices` asks for a MobiFlight board.
bool mobiflight_vendor(std::string_view vid);

struct DiscoveryRoots {
  std::string sys = "/sys";
  std::string dev = "/dev";
};

// USB and platform serial ports with a driver behind them (ttyACM*, ttyUSB*, ttyAMA*, ttyS*
// with a real UART). Prefers the stable /dev/serial/by-id link when there is one.
std::vector<FoundDevice> discover_serial_ports(const DiscoveryRoots& roots = {});
// /sys/class/i2c-dev: every bus the i2c-dev module exposes, with its adapter name.
std::vector<FoundDevice> discover_i2c_buses(const DiscoveryRoots& roots = {});
// /sys/class/net entries of ARPHRD_CAN type (280).
std::vector<FoundDevice> discover_can_interfaces(const DiscoveryRoots& roots = {});
// /dev/gpiochip*: label and line count, read through the gpio family's GpioChip (libgpiod).
std::vector<FoundDevice> discover_gpio_chips(const DiscoveryRoots& roots = {});

// One section of `devices`: "\nTITLE (N):", each found one with its snippet after a name
// (NAME1, NAME2, ...; pasted under `devices:` it passes check), or `none` when there is none.
std::string found_section(const char* title, const char* name, const std::vector<FoundDevice>& found, const char* none);

}  // namespace pb::daemon
