#include "daemon/families/device_discovery.hpp"
#include "diag/plural.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "drivers/gpio/gpio_chip.hpp"

namespace pb::daemon {
namespace {

namespace fs = std::filesystem;

std::string read_line(const fs::path& p) {
  std::ifstream in(p);
  std::string s;
  std::getline(in, s);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

std::vector<fs::path> entries(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) out.push_back(it->path());
  std::sort(out.begin(), out.end());
  return out;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// The USB device a tty belongs to: the first ancestor of its sysfs device with an idVendor.
fs::path usb_device_of(const fs::path& tty_dir) {
  std::error_code ec;
  auto p = fs::canonical(tty_dir / "device", ec);
  if (ec) return {};
  for (int depth = 0; depth < 6 && p.has_parent_path() && p != p.root_path(); ++depth, p = p.parent_path())
    if (fs::exists(p / "idVendor")) return p;
  return {};
}

// /dev/serial/by-id/NAME -> ../../ttyACM0: the by-id name that points at `tty`, if any.
std::string by_id_link(const DiscoveryRoots& roots, const std::string& tty) {
  for (const auto& link : entries(fs::path(roots.dev) / "serial" / "by-id")) {
    std::error_code ec;
    auto target = fs::read_symlink(link, ec);
    if (!ec && target.filename() == tty) return link.string();
  }
  return {};
}

std::string maestro_snippet(const std::string& port) { return "{ driver: maestro, port: " + yaml_quoted(port) + " }"; }

// Modbus needs at least one channel: a placeholder holding register to rename.
std::string modbus_snippet(const std::string& port) {
  return "{ driver: modbus, rtu: { port: " + yaml_quoted(port) +
         ", baud: 19200 }, channels: [{ name: reg0, unit: 1, table: holding, address: 0 }] }";
}

}  // namespace

std::string hid_snippet(const hid::HidDeviceInfo& d) {
  char ids[64];
  std::snprintf(ids, sizeof ids, "vid: 0x%04x, pid: 0x%04x", d.vid, d.pid);
  return std::string("{ driver: hid, match: { ") + ids + (d.serial.empty() ? "" : ", serial: " + yaml_quoted(d.serial)) +
         (d.interface >= 0 ? ", interface: " + std::to_string(d.interface) : "") + " } }";
}

std::string yaml_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

bool mobiflight_vendor(std::string_view vid) {
  return vid == "2341" || vid == "2a03" || vid == "1a86" || vid == "1b4f" || vid == "2e8a";
}

std::vector<FoundDevice> discover_serial_ports(const DiscoveryRoots& roots) {
  std::vector<FoundDevice> out;
  for (const auto& dir : entries(fs::path(roots.sys) / "class" / "tty")) {
    const std::string name = dir.filename().string();
    const bool usb = starts_with(name, "ttyACM") || starts_with(name, "ttyUSB");
    const bool uart = starts_with(name, "ttyAMA") || starts_with(name, "ttyS");
    if (!usb && !uart) continue;
    if (!fs::exists(dir / "device" / "driver")) continue;
    if (uart && read_line(dir / "type") == "0") continue;  // PORT_UNKNOWN: a placeholder, no UART
    FoundDevice d;
    d.path = (fs::path(roots.dev) / name).string();
    std::string port = d.path;
    if (auto link = by_id_link(roots, name); !link.empty()) port = link;
    if (auto u = usb_device_of(dir); !u.empty()) {
      const auto vid = read_line(u / "idVendor"), pid = read_line(u / "idProduct");
      const auto product = read_line(u / "product"), maker = read_line(u / "manufacturer");
      const auto serial = read_line(u / "serial");
      d.description = "USB " + vid + ":" + pid + " " + (maker.empty() ? "" : maker + " ") + product +
                      (serial.empty() ? "" : " (serial " + serial + ")");
      // Pololu (0x1ffb): the Maestro's first ACM port is its command port.
      d.suggestion = vid == "1ffb"                ? maestro_snippet(port)
                     : mobiflight_vendor(vid) ? "{ driver: mobiflight, port: " + yaml_quoted(port) + " }"
                                              : modbus_snippet(port);
      d.usb_vendor = vid;
    } else {
      std::error_code ec;
      const auto driver = fs::canonical(dir / "device" / "driver", ec).filename().string();
      d.description = driver.empty() ? "serial port" : "serial port (" + driver + ")";
      d.suggestion = modbus_snippet(port);
    }
    d.port = port;
    out.push_back(std::move(d));
  }
  return out;
}

std::vector<FoundDevice> discover_i2c_buses(const DiscoveryRoots& roots) {
  std::vector<FoundDevice> out;
  for (const auto& dir : entries(fs::path(roots.sys) / "class" / "i2c-dev")) {
    const std::string name = dir.filename().string();
    if (!starts_with(name, "i2c-")) continue;
    auto adapter = read_line(dir / "name");
    if (adapter.empty()) adapter = read_line(dir / "device" / "name");
    out.push_back({(fs::path(roots.dev) / name).string(), adapter.empty() ? "I2C bus" : adapter,
                   // The kernel's node name (the reader wants /dev/i2c-N, whatever root was scanned).
                   "{ driver: pca9685, bus: " + yaml_quoted("/dev/" + name) + ", address: 0x40 }", "", ""});
  }
  return out;
}

std::vector<FoundDevice> discover_can_interfaces(const DiscoveryRoots& roots) {
  std::vector<FoundDevice> out;
  for (const auto& dir : entries(fs::path(roots.sys) / "class" / "net")) {
    if (read_line(dir / "type") != "280") continue;  // ARPHRD_CAN
    const std::string name = dir.filename().string();
    const auto state = read_line(dir / "operstate");
    out.push_back({name, "CAN interface" + (state.empty() ? "" : " (" + state + ")"),
                   "{ driver: can, interface: " + yaml_quoted(name) + " }", "", ""});
  }
  return out;
}

std::vector<FoundDevice> discover_gpio_chips(const DiscoveryRoots& roots) {
  std::vector<FoundDevice> out;
  for (const auto& p : entries(fs::path(roots.dev))) {
    const std::string name = p.filename().string();
    if (!starts_with(name, "gpiochip")) continue;
    // A gpio device declares at least one line: a placeholder input on line 0 to rename.
    auto snippet = [](const std::string& chip) {
      return "{ driver: gpio, chip: " + yaml_quoted(chip) + ", inputs: { line0: { line: 0 } } }";
    };
    FoundDevice d{p.string(), "GPIO chip", snippet(name), "", ""};
    try {
      const auto chip = gpio::GpioChip::open(p.string());
      d.description = chip.label() + ", " + count_of(chip.num_lines(), "line");
      // A label names the chip across boots (numbers can change when another chip appears).
      if (!chip.label().empty()) d.suggestion = snippet(chip.label());
    } catch (const gpio::GpioError&) {
      d.description = "GPIO chip (not readable by this user)";
    }
    out.push_back(std::move(d));
  }
  return out;
}

std::string found_section(const char* title, const char* name, const std::vector<FoundDevice>& found, const char* none) {
  std::string out = "\n" + std::string(title) + " (" + std::to_string(found.size()) + "):\n";
  int n = 0;
  for (const auto& d : found)
    out += "  " + d.path + "  " + d.description + "\n    " + name + std::to_string(++n) + ": " + d.suggestion + "\n";
  if (found.empty()) out += "  " + std::string(none) + "\n";
  return out;
}

}  // namespace pb::daemon
