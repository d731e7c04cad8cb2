#include "drivers/hid/udev_monitor.hpp"

#include <libudev.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>

namespace pb::hid {

struct UdevMonitor::Impl : std::enable_shared_from_this<UdevMonitor::Impl> {
  Impl(boost::asio::io_context& loop, Handler h) : stream(loop), handler(std::move(h)) {}
  ~Impl() {
    // The fd belongs to the monitor: release it from Asio before libudev closes it.
    if (stream.is_open()) stream.release();
    if (monitor) udev_monitor_unref(monitor);
    if (ctx) udev_unref(ctx);
  }

  void wait() {
    stream.async_wait(boost::asio::posix::stream_descriptor::wait_read,
                      [weak = weak_from_this()](const boost::system::error_code& ec) {
                        auto self = weak.lock();
                        if (!self || ec) return;
                        self->drain();
                        self->wait();
                      });
  }

  void drain() {
    while (udev_device* d = udev_monitor_receive_device(monitor)) {
      const char* action = udev_device_get_action(d);
      const char* node = udev_device_get_devnode(d);
      std::string a = action ? action : "", n = node ? node : "";
      if (n.empty())
        if (const char* name = udev_device_get_sysname(d)) n = std::string("/dev/") + name;
      udev_device_unref(d);
      handler(a, n);
    }
  }

  struct udev* ctx = nullptr;
  udev_monitor* monitor = nullptr;
  boost::asio::posix::stream_descriptor stream;
  Handler handler;
  std::string error;
};

UdevMonitor::UdevMonitor(boost::asio::io_context& loop, Handler handler)
    : impl_(std::make_shared<Impl>(loop, std::move(handler))) {
  impl_->ctx = udev_new();
  if (!impl_->ctx) {
    impl_->error = "udev_new failed";
    return;
  }
  impl_->monitor = udev_monitor_new_from_netlink(impl_->ctx, "kernel");
  if (!impl_->monitor || udev_monitor_filter_add_match_subsystem_devtype(impl_->monitor, "hidraw", nullptr) < 0 ||
      udev_monitor_enable_receiving(impl_->monitor) < 0) {
    impl_->error = "cannot open a udev monitor on the kernel netlink socket (hot-plug falls back to retries; under "
                   "systemd the drop-in hid-hotplug.conf allows it, `panelbridge udev-rules --config FILE` says how)";
    return;
  }
  impl_->stream.assign(udev_monitor_get_fd(impl_->monitor));
  impl_->wait();
}

UdevMonitor::~UdevMonitor() {
  if (impl_->stream.is_open()) impl_->stream.cancel();
}

bool UdevMonitor::ok() const { return impl_->error.empty(); }
const std::string& UdevMonitor::error() const { return impl_->error; }

}  // namespace pb::hid
