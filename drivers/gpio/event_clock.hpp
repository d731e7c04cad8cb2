#pragma once
// The kernel's GPIO event timestamp as a steady_clock time point.
//
// The v1 uAPI stamps line events with CLOCK_MONOTONIC since Linux 5.7 (CLOCK_REALTIME before),
// and steady_clock is CLOCK_MONOTONIC on Linux. Which clock a stamp is on is told by which
// "now" it lies closer to; a realtime stamp is moved by the current realtime - monotonic gap.
// Pure: the two "now"s are given.
#include <chrono>

namespace pb::gpio {

std::chrono::steady_clock::time_point event_time(std::chrono::nanoseconds stamp,
                                                 std::chrono::nanoseconds monotonic_now,
                                                 std::chrono::nanoseconds realtime_now);

// The same with the clocks read now.
std::chrono::steady_clock::time_point event_time(std::chrono::nanoseconds stamp);

}  // namespace pb::gpio
