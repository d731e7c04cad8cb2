#pragma once
// One /dev/hidrawN node: open it and ask the kernel what it is (HIDIOCGRAWINFO, HIDIOCGRAWNAME,
// HIDIOCGRDESCSIZE + HIDIOCGRDESC: hidapi 0.13 has no call for the report descriptor).
#include <cstdint>
#include <string>
#include <vector>

namespace pb::hid {

struct HidrawInfo {
  std::uint32_t bus = 0;
  std::uint16_t vid = 0, pid = 0;
  std::string name;
  std::vector<std::uint8_t> descriptor;
};

// Opens read-write (falls back to read-only, then outputs fail with EBADF), non-blocking and
// close-on-exec. Returns the fd or -1 with `error` saying why.
int open_hidraw(const std::string& path, std::string& error);
// False with `error` set when an ioctl fails.
bool read_hidraw_info(int fd, HidrawInfo& info, std::string& error);
// Sends one output report (write) or feature report (HIDIOCSFEATURE); bytes[0] is the report id
// or 0. False with `error`.
bool send_hidraw_report(int fd, bool feature, const std::vector<std::uint8_t>& bytes, std::string& error);
// Asks the device for its input report `id` now (GET_REPORT over the control pipe: hidraw's
// HIDIOCGINPUT, kernel 5.11+), `bytes` data bytes long. `report` gets it as read() delivers
// input reports: the id first only when the device numbers its reports (`numbered`). False
// with `err` (errno: EPIPE a stall, EIO, ETIMEDOUT, ENOSYS or EINVAL/ENOTTY on older kernels)
// when the device or the kernel refuses. Blocks until the device answers (the kernel waits up
// to 5 s for one that never does).
bool get_input_report(int fd, std::uint8_t id, bool numbered, std::size_t bytes, std::vector<std::uint8_t>& report, int& err);

}  // namespace pb::hid
