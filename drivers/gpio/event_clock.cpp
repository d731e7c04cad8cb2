#include "drivers/gpio/event_clock.hpp"

#include <time.h>

namespace pb::gpio {

namespace {
std::chrono::nanoseconds read(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}
std::chrono::nanoseconds distance(std::chrono::nanoseconds a, std::chrono::nanoseconds b) { return a > b ? a - b : b - a; }
}  // namespace

std::chrono::steady_clock::time_point event_time(std::chrono::nanoseconds stamp, std::chrono::nanoseconds monotonic_now,
                                                 std::chrono::nanoseconds realtime_now) {
  using D = std::chrono::steady_clock::duration;
  if (distance(stamp, monotonic_now) <= distance(stamp, realtime_now))
    return std::chrono::steady_clock::time_point(std::chrono::duration_cast<D>(stamp));
  return std::chrono::steady_clock::time_point(std::chrono::duration_cast<D>(stamp - (realtime_now - monotonic_now)));
}

std::chrono::steady_clock::time_point event_time(std::chrono::nanoseconds stamp) {
  return event_time(stamp, read(CLOCK_MONOTONIC), read(CLOCK_REALTIME));
}

}  // namespace pb::gpio
