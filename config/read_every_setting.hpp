#pragma once
// `read_every_ms: N`: read a device that streams reports at most once every N ms. A 1 kHz HID
// throttle costs one loop wake-up per report (about 24 us each on the build VM, 2.4 % of a core
// before any work); read every 10 ms, the reports that came meanwhile are drained in one
// wake-up, each still delivered as its own batch with its own values (a button pressed and
// released inside the interval is still seen). What it costs is latency: a report in a stream
// waits up to N ms. A report after a quiet spell (a switch flipped) is read at once.
//
// The default is 8 ms (issue 28): a 1 kHz throttle then costs 125 wake-ups a second instead of
// 1,000, and no report waits longer than 10 ms for its read (8 ms and the timer's lateness). A
// panel that wants each report at once says `read_every_ms: 0`.
#include <chrono>

#include "config/section_keys.hpp"
#include "config/yaml_reader.hpp"

namespace pb::config {

// At most 50 ms: hidraw keeps 63 unread reports per reader and drops newer ones, so a 1 kHz
// device read less often than that would lose reports.
inline const KeySpec kReadEveryKey{.name = "read_every_ms", .type = KeyType::integer,
                                   .doc = "read a streaming device at most every N ms, its waiting reports in one "
                                          "wake-up (less CPU, up to N ms more latency; a report after a quiet "
                                          "spell is read at once); 0: each report as it comes",
                                   .min = 0, .max = 50, .default_text = "8"};

inline constexpr std::chrono::milliseconds kReadEveryDefault{8};

// The key's value (the default when absent or invalid; an invalid one is reported at its
// FILE:LINE:COL with the valid range).
inline std::chrono::milliseconds read_every_ms(MapReader& device) {
  const auto v = device.integer(kReadEveryKey.name);
  return v ? std::chrono::milliseconds(*v) : kReadEveryDefault;
}

}  // namespace pb::config
