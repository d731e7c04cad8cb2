#include "drivers/common/device_lifecycle.hpp"

#include <boost/asio/io_context.hpp>

namespace pb::drivers {

DeviceLifecycle::DeviceLifecycle(std::string label, config::Reconnect policy)
    : label_(std::move(label)), backoff_(policy.first, policy.max) {}

DeviceLifecycle::~DeviceLifecycle() { *alive_ = false; }

void DeviceLifecycle::start(boost::asio::io_context& loop, DriverEvents* events) {
  events_ = events;
  timer_ = std::make_unique<boost::asio::steady_timer>(loop);
  stopped_ = false;
  said_ = false;
}

void DeviceLifecycle::set_state(DeviceState s, const std::string& reason) {
  if (stopped_ && s != DeviceState::offline) return;
  if (said_ && s == state_ && reason == reason_) return;
  state_ = s;
  reason_ = reason;
  said_ = true;
  if (events_) events_->on_state(s, label_ + ": " + reason);
}

void DeviceLifecycle::retry_later(std::function<void()> reopen) {
  if (stopped_ || waiting_ || !timer_) return;
  waiting_ = true;
  timer_->expires_after(backoff_.next());
  timer_->async_wait([this, alive = alive_, reopen = std::move(reopen)](const boost::system::error_code& ec) {
    if (!*alive) return;
    waiting_ = false;
    if (ec || stopped_) return;
    reopen();
  });
}

bool DeviceLifecycle::opened() {
  const bool again = opened_once_;
  opened_once_ = true;
  backoff_.reset();
  return again;
}

void DeviceLifecycle::stop() {
  // Offline from now on, said only if the family says so (set_state(offline, "stopped")).
  state_ = DeviceState::offline;
  stopped_ = true;
  waiting_ = false;
  if (timer_) timer_->cancel();
}

}  // namespace pb::drivers
