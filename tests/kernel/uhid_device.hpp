#pragma once
// A virtual HID device through /dev/uhid, for tests inside the VM: the kernel makes a real
// /dev/hidrawN for it (hid-generic must be loaded), reports we send come out of hidraw, and
// output reports written to hidraw come back here as UHID_OUTPUT events.
//
// A thread serves the kernel's requests while the device exists, as firmware does: GET_REPORT
// (hidraw's HIDIOCGINPUT, which the HID driver asks at open) is answered with the device's
// current input report of that id (the last one sent with input(), or set with set_state()),
// or refused (EIO) when it has none or refuse_get_report() says so; output reports are
// queued for wait_output(). Without the thread, GET_REPORT would wait 5 s in the kernel.
#include <fcntl.h>
#include <linux/uhid.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace pb::testing {

class UhidDevice {
 public:
  UhidDevice(std::vector<std::uint8_t> descriptor, std::uint16_t vid, std::uint16_t pid, std::string name,
             std::string serial)
      : descriptor_(std::move(descriptor)), vid_(vid), pid_(pid), name_(std::move(name)), serial_(std::move(serial)) {
    numbered_ = uses_report_ids(descriptor_);
    create();
  }
  ~UhidDevice() { destroy(); }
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
    serving_ = true;
    server_ = std::thread([this] { serve(); });
  }

  void destroy() {
    if (fd_ < 0) return;
    serving_ = false;
    if (server_.joinable()) server_.join();
    uhid_event ev{};
    ev.type = UHID_DESTROY;
    send(ev);
    ::close(fd_);
    fd_ = -1;
  }

  // Sends an input report (the report id first when the device numbers them) and makes it
  // the device's current state of that id.
  void input(const std::vector<std::uint8_t>& report) {
    set_state(report);
    uhid_event ev{};
    ev.type = UHID_INPUT2;
    ev.u.input2.size = std::uint16_t(report.size());
    std::memcpy(ev.u.input2.data, report.data(), report.size());
    send(ev);
  }

  // The device's current input report (what GET_REPORT answers) without sending it: a lever
  // at rest on a device with idle rate 0. As input() takes it: the id first when numbered.
  void set_state(const std::vector<std::uint8_t>& report) {
    std::lock_guard lk(m_);
    state_[numbered_ && !report.empty() ? report[0] : 0] = report;
  }

  void refuse_get_report(bool refuse) { refuse_ = refuse; }
  int get_reports() const { return get_reports_; }  // GET_REPORT requests seen

  // Output reports written to hidraw, in order; waits for the next one up to `timeout`.
  std::optional<std::vector<std::uint8_t>> wait_output(std::chrono::milliseconds timeout) {
    std::unique_lock lk(m_);
    if (!cv_.wait_for(lk, timeout, [&] { return !outputs_.empty(); })) return std::nullopt;
    auto out = std::move(outputs_.front());
    outputs_.pop_front();
    return out;
  }

 private:
  // Whether the descriptor has a Report ID item (its reports then start with their id).
  static bool uses_report_ids(const std::vector<std::uint8_t>& d) {
    for (std::size_t i = 0; i < d.size();) {
      const std::uint8_t prefix = d[i];
      if (prefix == 0xFE) {  // a long item: its size is the next byte
        i += 3 + (i + 1 < d.size() ? d[i + 1] : 0);
        continue;
      }
      if ((prefix & 0xFC) == 0x84) return true;
      const std::size_t size = (prefix & 3) == 3 ? 4 : (prefix & 3);
      i += 1 + size;
    }
    return false;
  }

  void serve() {
    while (serving_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) != 1) continue;
      uhid_event ev{};
      if (::read(fd_, &ev, sizeof ev) <= 0) continue;
      if (ev.type == UHID_OUTPUT) {
        std::lock_guard lk(m_);
        const std::uint8_t* data = ev.u.output.data;  // a packed field: by pointer
        outputs_.emplace_back(data, data + ev.u.output.size);
        cv_.notify_all();
      } else if (ev.type == UHID_GET_REPORT) {
        ++get_reports_;
        answer_get_report(ev.u.get_report.id, ev.u.get_report.rnum, ev.u.get_report.rtype);
      }
    }
  }

  void answer_get_report(std::uint32_t id, std::uint8_t rnum, std::uint8_t rtype) {
    uhid_event reply{};
    reply.type = UHID_GET_REPORT_REPLY;
    reply.u.get_report_reply.id = id;
    std::lock_guard lk(m_);
    auto it = state_.find(rnum);
    if (refuse_ || rtype != UHID_INPUT_REPORT || it == state_.end()) {
      reply.u.get_report_reply.err = EIO;
    } else {
      // As the transports hand it to hidraw: the report number first, 0 for a device that
      // does not number its reports, then the data.
      std::vector<std::uint8_t> data;
      if (!numbered_) data.push_back(0);
      data.insert(data.end(), it->second.begin(), it->second.end());
      reply.u.get_report_reply.size = std::uint16_t(data.size());
      std::memcpy(reply.u.get_report_reply.data, data.data(), data.size());
    }
    // Never throws on this thread: a failed reply makes the kernel time out, which the test sees.
    [[maybe_unused]] auto n = ::write(fd_, &reply, sizeof reply);
  }

  void send(const uhid_event& ev) {
    if (::write(fd_, &ev, sizeof ev) != ssize_t(sizeof ev))
      throw std::runtime_error(std::string("write /dev/uhid: ") + std::strerror(errno));
  }

  std::vector<std::uint8_t> descriptor_;
  std::uint16_t vid_, pid_;
  std::string name_, serial_;
  int fd_ = -1;
  std::mutex m_;
  std::condition_variable cv_;
  bool numbered_ = true;
  std::map<std::uint8_t, std::vector<std::uint8_t>> state_;
  std::deque<std::vector<std::uint8_t>> outputs_;
  std::atomic<bool> refuse_{false};
  std::atomic<int> get_reports_{0};
  std::atomic<bool> serving_{false};
  std::thread server_;
};

}  // namespace pb::testing
