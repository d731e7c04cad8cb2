#pragma once
// USB devices for the Maestro VM tests, made with configfs (libcomposite) on dummy_hcd:
//   AcmGadget:  a CDC-ACM serial function. The host side gets /dev/ttyACM0 (as a Maestro's
//               command port appears), the gadget side /dev/ttyGS0, so a test reads exactly
//               what the driver wrote and answers as the Maestro would.
//   FfsMaestro: a FunctionFS function with the Maestro's vendor and product id whose ep0 this
//               process serves: every SETUP it sees is recorded, OUT requests are ACKed and IN
//               requests answered with bytes the test chooses. FUNCTIONFS_ALL_CTRL_RECIP makes
//               the composite layer hand device-recipient vendor requests (the Maestro's) to it.
#include <dirent.h>
#include <fcntl.h>
#include <linux/usb/ch9.h>
#include <linux/usb/functionfs.h>
#include <poll.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "usb_gadget.hpp"

namespace pb::testing {

[[noreturn]] inline void gadget_fail(const std::string& what) { configfs::fail(what); }

// The configfs part both share: a gadget with one function in one configuration.
class ConfigfsGadget {
 public:
  ConfigfsGadget(const std::string& name, std::uint16_t vid, std::uint16_t pid, const std::string& serial,
                 const std::string& function)
      : dir_("/sys/kernel/config/usb_gadget/" + name), function_(function) {
    if (::access("/sys/kernel/config/usb_gadget", F_OK) != 0 &&
        ::mount("none", "/sys/kernel/config", "configfs", 0, nullptr) != 0 && errno != EBUSY)
      gadget_fail("mount configfs");
    mk(dir_);
    put("idVendor", hex(vid));
    put("idProduct", hex(pid));
    put("bcdDevice", "0x0100");
    mk(dir_ + "/strings/0x409");
    put("strings/0x409/serialnumber", serial);
    put("strings/0x409/manufacturer", "panelbridge tests");
    put("strings/0x409/product", "Gadget " + name);
    mk(dir_ + "/functions/" + function);
    mk(dir_ + "/configs/c.1/strings/0x409");
    put("configs/c.1/strings/0x409/configuration", "test");
  }

  // Links the function into the configuration (after a FunctionFS function got its descriptors).
  void link() {
    if (::symlink((dir_ + "/functions/" + function_).c_str(), (dir_ + "/configs/c.1/" + function_).c_str()) != 0)
      gadget_fail("symlink " + function_);
  }
  void plug() { put("UDC", first_udc()); }
  void unplug() { put("UDC", "\n"); }

 private:
  static std::string hex(std::uint16_t v) { return configfs::hex(v); }
  static void mk(const std::string& path) { configfs::mk(path); }
  void put(const std::string& file, const std::string& value) { configfs::put(dir_, file, value); }
  static std::string first_udc() { return configfs::first_udc(); }

  std::string dir_, function_;
};

inline bool wait_for_path(const std::string& path, int tenths) {
  for (int i = 0; i < tenths; ++i) {
    if (::access(path.c_str(), F_OK) == 0) return true;
    ::usleep(100000);
  }
  return ::access(path.c_str(), F_OK) == 0;
}

class AcmGadget {
 public:
  AcmGadget(std::uint16_t vid, std::uint16_t pid, const std::string& serial)
      : gadget_("pbacm", vid, pid, serial, "acm.usb0") {
    gadget_.link();
    gadget_.plug();
  }
  void plug() { gadget_.plug(); }
  void unplug() { gadget_.unplug(); }

 private:
  ConfigfsGadget gadget_;
};

// One SETUP as the device saw it.
struct SetupRecord {
  std::uint8_t request_type, request;
  std::uint16_t value, index, length;
};

class FfsMaestro {
 public:
  // Answers IN requests: the bytes to return for this SETUP (at most wLength are sent).
  using Answer = std::function<std::vector<std::uint8_t>(const SetupRecord&)>;

  FfsMaestro(std::uint16_t pid, const std::string& serial, Answer answer)
      : gadget_("pbmaestro", 0x1ffb, pid, serial, "ffs.maestro"), answer_(std::move(answer)) {
    const std::string mnt = "/dev/ffs-maestro";
    if (::mkdir(mnt.c_str(), 0755) != 0 && errno != EEXIST) gadget_fail("mkdir " + mnt);
    if (::mount("maestro", mnt.c_str(), "functionfs", 0, nullptr) != 0) gadget_fail("mount functionfs");
    ep0_ = ::open((mnt + "/ep0").c_str(), O_RDWR);
    if (ep0_ < 0) gadget_fail("open ep0");
    write_descriptors();
    gadget_.link();
    gadget_.plug();
    server_ = std::thread([this] { serve(); });
  }
  ~FfsMaestro() {
    stop_ = true;
    if (server_.joinable()) server_.join();
    ::close(ep0_);
  }

  std::vector<SetupRecord> requests() {
    std::lock_guard lock(mutex_);
    return requests_;
  }
  void unplug() { gadget_.unplug(); }

 private:
  void write_descriptors() {
    // Little-endian hosts only (x86_64 here), so the __le fields are written as they are.
    struct [[gnu::packed]] {
      usb_functionfs_descs_head_v2 header;
      __le32 fs_count, hs_count;
      struct [[gnu::packed]] {
        usb_interface_descriptor intf;
        usb_endpoint_descriptor_no_audio in, out;
      } fs, hs;
    } d{};
    d.header.magic = FUNCTIONFS_DESCRIPTORS_MAGIC_V2;
    d.header.length = sizeof d;
    d.header.flags = FUNCTIONFS_HAS_FS_DESC | FUNCTIONFS_HAS_HS_DESC | FUNCTIONFS_ALL_CTRL_RECIP;
    d.fs_count = d.hs_count = 3;
    for (auto* s : {&d.fs, &d.hs}) {
      // The Maestro's native interface is vendor specific (class 0xFF); the two bulk endpoints
      // only make it an ordinary function, nothing uses them.
      s->intf = {USB_DT_INTERFACE_SIZE, USB_DT_INTERFACE, 0, 0, 2, USB_CLASS_VENDOR_SPEC, 0, 0, 0};
      const std::uint16_t mps = s == &d.fs ? 64 : 512;
      s->in = {USB_DT_ENDPOINT_SIZE, USB_DT_ENDPOINT, 1 | USB_DIR_IN, USB_ENDPOINT_XFER_BULK, mps, 0};
      s->out = {USB_DT_ENDPOINT_SIZE, USB_DT_ENDPOINT, 2 | USB_DIR_OUT, USB_ENDPOINT_XFER_BULK, mps, 0};
    }
    if (::write(ep0_, &d, sizeof d) != ssize_t(sizeof d)) gadget_fail("write FunctionFS descriptors");
    struct [[gnu::packed]] {
      usb_functionfs_strings_head header;
    } s{};
    s.header.magic = FUNCTIONFS_STRINGS_MAGIC;
    s.header.length = sizeof s;
    s.header.str_count = 0;
    s.header.lang_count = 0;
    if (::write(ep0_, &s, sizeof s) != ssize_t(sizeof s)) gadget_fail("write FunctionFS strings");
  }

  void serve() {
    while (!stop_) {
      pollfd p{ep0_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      usb_functionfs_event ev[4];
      const ssize_t n = ::read(ep0_, ev, sizeof ev);
      if (n <= 0) continue;
      for (ssize_t i = 0; i < n / ssize_t(sizeof ev[0]); ++i) {
        if (ev[i].type != FUNCTIONFS_SETUP) continue;
        const auto& c = ev[i].u.setup;
        SetupRecord r{c.bRequestType, c.bRequest, c.wValue, c.wIndex, c.wLength};
        {
          std::lock_guard lock(mutex_);
          requests_.push_back(r);
        }
        if (r.request_type & USB_DIR_IN) {
          auto data = answer_(r);
          if (data.size() > r.length) data.resize(r.length);
          if (::write(ep0_, data.data(), data.size()) < 0) std::perror("ffs: write ep0");
        } else {
          std::vector<std::uint8_t> data(r.length);
          if (::read(ep0_, data.data(), data.size()) < 0) std::perror("ffs: ack on ep0");  // 0 bytes: ACK
        }
      }
    }
  }

  ConfigfsGadget gadget_;
  Answer answer_;
  int ep0_ = -1;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<SetupRecord> requests_;
  std::thread server_;
};

}  // namespace pb::testing
