#pragma once
// For the device-discovery tests: a /sys and /dev under a test's folder, written as the kernel
// lays them out for a USB serial device (discover_serial_ports() reads them through its roots).
#include <filesystem>
#include <fstream>
#include <string>

namespace pb::test {

// One attribute file (a line, as sysfs shows it), its folders created.
inline void sysfs_file(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text << "\n";
}

// The tty node `tty` of interface 0 of the USB device at `usb` (its idVendor... files are the
// caller's), linked from ROOT/sys/class/tty as the kernel does.
inline void sysfs_usb_tty(const std::filesystem::path& root, const std::filesystem::path& usb, const std::string& tty) {
  namespace fs = std::filesystem;
  auto intf = usb / (usb.filename().string() + ":1.0");
  fs::create_directories(intf / "driver");
  auto ttydir = intf / "tty" / tty;
  fs::create_directories(ttydir);
  fs::create_directory_symlink(intf, ttydir / "device");
  fs::create_directories(root / "sys/class/tty");
  fs::create_directory_symlink(ttydir, root / "sys/class/tty" / tty);
}

}  // namespace pb::test
