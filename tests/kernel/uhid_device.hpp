#pragma once
// A virtual HID device through /dev/uhid, for tests inside the VM: the kernel makes a real
// /dev/hidrawN for it (hid-generic must be loaded), reports we send come out of hidraw, and
// output reports written to hidraw come back here as UHID_OUTPUT events.
#include <fcntl.h>
#include <linux/uhid.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pb::testing {

class UhidDevice {
 public:
  UhidDevice(std::vector<std::uint8_t> descriptor, std::uint16_t vid, std::uint16_t pid, std::string name,
             std::string serial)
      : descriptor_(std::move(descriptor)), vid_(vid), pid_(pid), name_(std::move(name)), serial_(std::move(serial)) {
    create();
  }
  ~UhidDevice() {
    destroy();
  }
  UhidDevice(const UhidDevice&) = delete;
  UhidDevice& operator=(const UhidDevice&) = delete;

  void create() {
    if (fd_ >= 0) return;
    fd_ = ::open("/dev/uhid", O_RDWR | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error(std::string("open /dev/uhid: ") + std::strerror(errno));
    uhid_event ev{};
    ev.type = UHID_CREATE2;
    std::snprintf(reinterpret_cast<char*>(ev.u.create2.name), sizeof ev.u.create2.name, "%s", name_.c_str());
    std::snprintf(reinterpret_cast<char*>(ev.u.create2.uniq), sizeof ev.u.create2.uniq, "%s", serial_.c_str());
    ev.u.create2.rd_size = std::uint16_t(descriptor_.size());
    std::memcpy(ev.u.create2.rd_data, descriptor_.data(), descriptor_.size());
    ev.u.create2.bus = BUS_USB;
    ev.u.create2.vendor = vid_;
    ev.u.create2.product = pid_;
    send(ev);
  }

  void destroy() {
    if (fd_ < 0) return;
    uhid_event ev{};
    ev.type = UHID_DESTROY;
    send(ev);
    ::close(fd_);
    fd_ = -1;
  }

  void input(const std::vector<std::uint8_t>& report) {
    uhid_event ev{};
    ev.type = UHID_INPUT2;
    ev.u.input2.size = std::uint16_t(report.size());
    std::memcpy(ev.u.input2.data, report.data(), report.size());
    send(ev);
  }

  // Reads uhid events (START, OPEN, CLOSE are skipped) until an output report arrives.
  std::optional<std::vector<std::uint8_t>> wait_output(std::chrono::milliseconds timeout) {
    auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 100) != 1) continue;
      uhid_event ev{};
      if (::read(fd_, &ev, sizeof ev) <= 0) return std::nullopt;
      if (ev.type == UHID_OUTPUT) return std::vector<std::uint8_t>(ev.u.output.data, ev.u.output.data + ev.u.output.size);
    }
    return std::nullopt;
  }

 private:
  void send(const uhid_event& ev) {
    if (::write(fd_, &ev, sizeof ev) != ssize_t(sizeof ev))
      throw std::runtime_error(std::string("write /dev/uhid: ") + std::strerror(errno));
  }

  std::vector<std::uint8_t> descriptor_;
  std::uint16_t vid_, pid_;
  std::string name_, serial_;
  int fd_ = -1;
};

}  // namespace pb::testing
