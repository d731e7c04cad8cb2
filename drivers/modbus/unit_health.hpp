#pragma once
// The health of one unit on a bus, from the outcomes of its exchanges. Pure, time passed in.
//
// States:
//   offline   no answer yet, or `offline_after` consecutive exchanges failed (timeout, CRC or
//             framing garbage). Polls are skipped until the backoff expires; then one probe
//             exchange is allowed, and its failure doubles the backoff (up to max).
//   degraded  the unit answers, but its last exchange failed (fewer than `offline_after` in a
//             row), or it refuses some request with an exception response (e.g. an address it
//             does not have) that has not succeeded since.
//   online    the last exchange succeeded and no request is refused.
// A unit starts offline with its first probe allowed at once. Exception responses prove the
// unit is alive, so they never make it offline.
#include <chrono>
#include <cstdint>
#include <set>
#include <vector>

#include "drivers/common/driver.hpp"
#include "io/backoff.hpp"

namespace pb::modbus {

using pb::Backoff;

struct HealthPolicy {
  int offline_after = 3;
  std::chrono::steady_clock::duration backoff_initial = std::chrono::milliseconds(100);
  std::chrono::steady_clock::duration backoff_max = std::chrono::seconds(5);
};

class UnitHealth {
 public:
  using Clock = std::chrono::steady_clock;
  using State = drivers::DeviceState;

  explicit UnitHealth(const HealthPolicy& p);

  State state() const;
  // False while offline and the backoff has not expired.
  bool may_exchange(Clock::time_point now) const;
  // When an offline unit may be probed next (time_point::min() when it may now).
  Clock::time_point retry_at() const { return retry_at_; }

  // `request` identifies what was asked (a read or an output), so that an exception clears
  // only when that same request later succeeds.
  void on_success(std::uint32_t request, Clock::time_point now);
  void on_failure(Clock::time_point now);
  void on_exception(std::uint32_t request, Clock::time_point now);
  // The bus reconnected: whatever the unit was, probe it at once.
  void reset();

  int consecutive_failures() const { return failures_; }

 private:
  HealthPolicy policy_;
  Backoff backoff_;
  bool offline_ = true;
  int failures_ = 0;
  Clock::time_point retry_at_ = Clock::time_point::min();
  std::set<std::uint32_t> refused_;
};

// The device's state from its bus and units: offline when the bus is down or every unit is
// offline, online when every unit is online, degraded otherwise. A panel with one dead module
// still works with the others, so one offline unit makes the device degraded, not offline.
drivers::DeviceState combine_states(bool bus_up, const std::vector<drivers::DeviceState>& units);

}  // namespace pb::modbus
