// The kernel's event timestamps land on steady_clock whichever clock the kernel used.
#include "drivers/gpio/event_clock.hpp"

#include <gtest/gtest.h>

namespace pb::gpio {
namespace {

using namespace std::chrono_literals;
using std::chrono::nanoseconds;

TEST(GpioEventClock, MonotonicStampIsTakenAsIs) {
  const nanoseconds mono = 5000s, real = 1'700'000'000s;
  EXPECT_EQ(event_time(mono - 3ms, mono, real).time_since_epoch(), mono - 3ms);
}

TEST(GpioEventClock, RealtimeStampIsMovedOntoTheMonotonicClock) {
  const nanoseconds mono = 5000s, real = 1'700'000'000s;
  EXPECT_EQ(event_time(real - 3ms, mono, real).time_since_epoch(), mono - 3ms);
}

TEST(GpioEventClock, AStampOfNowReadsAsNow) {
  const auto before = std::chrono::steady_clock::now();
  const auto t = event_time(before.time_since_epoch());
  EXPECT_EQ(t, before);
}

}  // namespace
}  // namespace pb::gpio
