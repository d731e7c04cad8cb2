#include "drivers/hid/hidraw_node.hpp"

#include <fcntl.h>
#include <linux/hidraw.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace pb::hid {

int open_hidraw(const std::string& path, std::string& error) {
  int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0 && errno == EACCES) fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) error = "cannot open " + path + ": " + std::strerror(errno) +
                      (errno == EACCES ? " (a udev rule granting the panelbridge user access is needed)" : "");
  return fd;
}

bool read_hidraw_info(int fd, HidrawInfo& info, std::string& error) {
  hidraw_devinfo di{};
  if (::ioctl(fd, HIDIOCGRAWINFO, &di) < 0) {
    error = std::string("HIDIOCGRAWINFO: ") + std::strerror(errno);
    return false;
  }
  info.bus = di.bustype;
  info.vid = std::uint16_t(di.vendor);
  info.pid = std::uint16_t(di.product);
  char name[256] = {};
  if (::ioctl(fd, HIDIOCGRAWNAME(sizeof name - 1), name) >= 0) info.name = name;
  int size = 0;
  if (::ioctl(fd, HIDIOCGRDESCSIZE, &size) < 0) {
    error = std::string("HIDIOCGRDESCSIZE: ") + std::strerror(errno);
    return false;
  }
  hidraw_report_descriptor rd{};
  rd.size = std::uint32_t(size);
  if (::ioctl(fd, HIDIOCGRDESC, &rd) < 0) {
    error = std::string("HIDIOCGRDESC: ") + std::strerror(errno);
    return false;
  }
  info.descriptor.assign(rd.value, rd.value + std::min<std::uint32_t>(rd.size, HID_MAX_DESCRIPTOR_SIZE));
  return true;
}

bool send_hidraw_report(int fd, bool feature, const std::vector<std::uint8_t>& bytes, std::string& error) {
  if (feature) {
    std::vector<std::uint8_t> b = bytes;  // the ioctl takes a non-const buffer
    if (::ioctl(fd, HIDIOCSFEATURE(b.size()), b.data()) < 0) {
      error = std::string("HIDIOCSFEATURE: ") + std::strerror(errno);
      return false;
    }
    return true;
  }
  ssize_t n = ::write(fd, bytes.data(), bytes.size());
  if (n != ssize_t(bytes.size())) {
    error = n < 0 ? std::string("write: ") + std::strerror(errno) : "short write";
    return false;
  }
  return true;
}

bool get_input_report(int fd, std::uint8_t id, bool numbered, std::size_t bytes, std::vector<std::uint8_t>& report,
                      int& err) {
  // The first byte is the report number going in, and (for every transport) coming back too,
  // 0 for a device without numbered reports; the data follows.
  std::vector<std::uint8_t> buf(1 + bytes, 0);
  buf[0] = id;
  const int n = ::ioctl(fd, HIDIOCGINPUT(buf.size()), buf.data());
  if (n < 0) {
    err = errno;
    return false;
  }
  if (n < 1) {
    err = EIO;
    return false;
  }
  report.assign(buf.begin() + (numbered ? 0 : 1), buf.begin() + n);
  return true;
}

}  // namespace pb::hid
