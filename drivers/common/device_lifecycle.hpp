#pragma once
// One lifecycle every family uses, so reconnecting and saying the device's state are written
// once: the family's own steps (open the device, read it, write it) call these.
//
//   start(loop, events)   the family opens its device; whatever the first state is, it is said
//                         (a device missing at start says why at once);
//   set_state(s, reason)  said to DriverEvents::on_state as "LABEL: reason" when the state or
//                         the reason differs from the last said one: one rule for every family;
//   retry_later(reopen)   the open failed or the device was lost: `reopen` runs after the
//                         backoff (first_ms, doubling up to max_ms; one wait at a time);
//   opened()              the device is open: the backoff starts again from first_ms; true for
//                         every open after the first (a reconnect, which the family counts);
//   stop()                no more retries; the state is offline (said only if the family then
//                         says set_state(offline, "stopped")); nothing else is said after it.
// The latest value per output channel while the device is away is the family's own (each
// keeps it in the form its device takes: a report, a register image, a frame).
// All calls on the loop thread; a family whose work runs on a thread of its own (the
// steppers) posts to the loop first.
#include <boost/asio/steady_timer.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "config/reconnect_setting.hpp"
#include "io/backoff.hpp"
#include "drivers/common/driver.hpp"

namespace pb::drivers {

class DeviceLifecycle {
 public:
  // `label` names the device in every state it says: "device 'stick'", or with what the family
  // adds, "device 'servos' (pca9685 0x40 on /dev/i2c-1)".
  DeviceLifecycle(std::string label, config::Reconnect policy);
  ~DeviceLifecycle();
  DeviceLifecycle(const DeviceLifecycle&) = delete;
  DeviceLifecycle& operator=(const DeviceLifecycle&) = delete;

  void start(boost::asio::io_context& loop, DriverEvents* events);
  void set_state(DeviceState s, const std::string& reason);
  void retry_later(std::function<void()> reopen);
  // The same for a device whose state its loop handlers share (a driver's Impl): `reopen`
  // (&Impl::open) runs on it after the backoff if it is still alive then.
  template <class Device>
  void retry_later(std::weak_ptr<Device> device, void (Device::*reopen)()) {
    retry_later([device = std::move(device), reopen] {
      if (auto self = device.lock()) (self.get()->*reopen)();
    });
  }
  bool opened();
  void stop();
  // Nothing more is said to the events (a driver destroyed after the daemon's events are gone).
  void detach() { events_ = nullptr; }

  DeviceState state() const { return state_; }
  const std::string& reason() const { return reason_; }
  const std::string& label() const { return label_; }
  bool stopped() const { return stopped_; }
  bool waiting() const { return waiting_; }  // a retry is armed
  std::chrono::steady_clock::duration next_delay() const { return backoff_.peek(); }

 private:
  std::string label_;
  Backoff backoff_;
  DriverEvents* events_ = nullptr;
  std::unique_ptr<boost::asio::steady_timer> timer_;
  // Shared with the timer's handler: a lifecycle destroyed while waiting is not touched.
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
  DeviceState state_ = DeviceState::offline;
  std::string reason_;
  bool said_ = false;    // a state was said since start()
  bool opened_once_ = false;
  bool waiting_ = false;
  bool stopped_ = false;
};

}  // namespace pb::drivers
