#pragma once
// Exponential backoff: initial, 2x, 4x, ... capped at max. Pure. Every family that reopens a
// device (DeviceLifecycle), the Modbus units that stop answering and the links that reconnect
// (the X-Plane Web API) use it.
#include <algorithm>
#include <chrono>

namespace pb {

class Backoff {
 public:
  using Duration = std::chrono::steady_clock::duration;
  Backoff(Duration initial, Duration max) : initial_(initial), max_(max), next_(initial) {}

  // The delay to wait now; the following one doubles.
  Duration next() {
    const Duration d = next_;
    next_ = std::min(next_ * 2, max_);
    return d;
  }
  void reset() { next_ = initial_; }
  Duration peek() const { return next_; }

 private:
  Duration initial_, max_, next_;
};

}  // namespace pb
