#pragma once
// A USB device made with configfs (libcomposite) on dummy_hcd, for tests inside the VM: the
// gadget's HID function is plugged into the emulated host controller, so the host side sees a
// real USB HID device bound by usbhid, with the chosen vid, pid and serial. Reports written to
// /dev/hidgN go to the host as interrupt IN transfers.
#include <dirent.h>
#include <fcntl.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pb::testing {

// The configfs files every gadget writes (the Maestro gadgets of maestro_gadgets.hpp too).
namespace configfs {

[[noreturn]] inline void fail(const std::string& what) { throw std::runtime_error(what + ": " + std::strerror(errno)); }

inline std::string hex(std::uint16_t v) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%04x", v);
  return b;
}

// mkdir -p
inline void mk(const std::string& path) {
  for (std::size_t i = 1; i <= path.size(); ++i)
    if (i == path.size() || path[i] == '/') {
      const auto p = path.substr(0, i);
      if (::mkdir(p.c_str(), 0755) != 0 && errno != EEXIST) fail("mkdir " + p);
    }
}

inline void put(const std::string& dir, const std::string& file, const std::string& value) {
  std::ofstream f(dir + "/" + file, std::ios::binary);
  f << value;
  f.close();
  if (!f) fail("write " + dir + "/" + file);
}

// The (only) USB device controller, dummy_hcd's.
inline std::string first_udc() {
  DIR* d = ::opendir("/sys/class/udc");
  if (!d) fail("opendir /sys/class/udc (is dummy_hcd loaded?)");
  std::string name;
  while (dirent* e = ::readdir(d))
    if (e->d_name[0] != '.') name = e->d_name;
  ::closedir(d);
  if (name.empty()) throw std::runtime_error("no USB device controller in /sys/class/udc");
  return name;
}

}  // namespace configfs

class UsbHidGadget {
 public:
  UsbHidGadget(std::string name, std::uint16_t vid, std::uint16_t pid, std::string serial,
               const std::vector<std::uint8_t>& descriptor, unsigned report_length)
      : dir_("/sys/kernel/config/usb_gadget/" + name) {
    if (::access("/sys/kernel/config/usb_gadget", F_OK) != 0 &&
        ::mount("none", "/sys/kernel/config", "configfs", 0, nullptr) != 0 && errno != EBUSY)
      fail("mount configfs");
    mk(dir_);
    put("idVendor", hex(vid));
    put("idProduct", hex(pid));
    mk(dir_ + "/strings/0x409");
    put("strings/0x409/serialnumber", serial);
    put("strings/0x409/manufacturer", "panelbridge tests");
    put("strings/0x409/product", "Gadget " + name);
    mk(dir_ + "/functions/hid.usb0");
    put("functions/hid.usb0/protocol", "0");
    put("functions/hid.usb0/subclass", "0");
    put("functions/hid.usb0/report_length", std::to_string(report_length));
    put("functions/hid.usb0/report_desc", std::string(descriptor.begin(), descriptor.end()));
    mk(dir_ + "/configs/c.1/strings/0x409");
    put("configs/c.1/strings/0x409/configuration", "test");
    if (::symlink((dir_ + "/functions/hid.usb0").c_str(), (dir_ + "/configs/c.1/hid.usb0").c_str()) != 0) fail("symlink");
    udc_ = first_udc();
    plug();
  }

  void plug() { put("UDC", udc_); }
  void unplug() { put("UDC", "\n"); }

  // Sends one input report to the host (blocks until the controller takes it).
  void send(const std::vector<std::uint8_t>& report) {
    int fd = ::open("/dev/hidg0", O_RDWR | O_CLOEXEC);
    if (fd < 0) fail("open /dev/hidg0");
    ssize_t n = ::write(fd, report.data(), report.size());
    ::close(fd);
    if (n != ssize_t(report.size())) fail("write /dev/hidg0");
  }

 private:
  [[noreturn]] static void fail(const std::string& what) { configfs::fail(what); }
  static std::string hex(std::uint16_t v) { return configfs::hex(v); }
  static void mk(const std::string& path) { configfs::mk(path); }
  void put(const std::string& file, const std::string& value) { configfs::put(dir_, file, value); }
  static std::string first_udc() { return configfs::first_udc(); }

  std::string dir_;
  std::string udc_;
};

}  // namespace pb::testing
