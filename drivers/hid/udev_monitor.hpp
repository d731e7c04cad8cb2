#pragma once
// Hot-plug: a libudev monitor on the "kernel" netlink source for the hidraw subsystem. The
// kernel source needs no udevd (the "udev" source would wait for udevd's processed events,
// which never come on a machine or VM without it). Its fd joins the Asio loop; no thread.
#include <functional>
#include <memory>
#include <string>

namespace boost::asio {
class io_context;
}

namespace pb::hid {

class UdevMonitor {
 public:
  // action: "add", "remove", ...; devnode: /dev/hidrawN (may be empty on remove).
  using Handler = std::function<void(const std::string& action, const std::string& devnode)>;
  UdevMonitor(boost::asio::io_context& loop, Handler handler);
  ~UdevMonitor();
  UdevMonitor(const UdevMonitor&) = delete;
  UdevMonitor& operator=(const UdevMonitor&) = delete;

  bool ok() const;              // false if libudev could not open the netlink socket
  const std::string& error() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;  // shared with pending waits, which check it is still alive
};

}  // namespace pb::hid
