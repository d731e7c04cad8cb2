#pragma once
// The outputs' pending values. Pure, with the time passed in.
//
// Rules it keeps:
//  - the latest value per output wins (set() overwrites what is not yet written);
//  - an output is written only when its value differs from what the device last confirmed
//    (write on change), and at most once per its min_period;
//  - after forget_device() (a reconnect: the device may have restarted and lost its state)
//    every output that has a value is written again;
//  - a failed write stays pending and is retried no sooner than the delay given.
#include <chrono>
#include <cstddef>
#include <optional>
#include <vector>

#include "drivers/modbus/value_codec.hpp"

namespace pb::modbus {

class WriteQueue {
 public:
  using Clock = std::chrono::steady_clock;

  explicit WriteQueue(std::vector<Clock::duration> min_periods);

  void set(std::size_t output, const RawValue& value);
  // Outputs to write now, ascending.
  std::vector<std::size_t> due(Clock::time_point now) const;
  // When the next pending output becomes due (throttled by min_period or a retry delay);
  // nullopt if nothing is pending.
  std::optional<Clock::time_point> next_due() const;
  // When this output becomes due (time_point::min() if it is due now); nullopt if not pending.
  std::optional<Clock::time_point> due_at(std::size_t output) const;
  const RawValue& desired(std::size_t output) const { return slots_[output].desired.value(); }

  // The device confirmed `value` (what was sent, which may already be superseded).
  void written(std::size_t output, const RawValue& value, Clock::time_point now);
  void failed(std::size_t output, Clock::time_point now, Clock::duration retry_after);
  void forget_device();

  bool pending(std::size_t output) const;
  // The value the device confirmed, when it is still the latest one (not pending): what a
  // batch may write again to close a gap between due outputs.
  std::optional<RawValue> settled(std::size_t output) const;
  Clock::duration min_period(std::size_t output) const { return slots_.at(output).min_period; }
  bool any_pending() const;
  std::size_t size() const { return slots_.size(); }

 private:
  struct Slot {
    std::optional<RawValue> desired;
    std::optional<RawValue> on_device;
    Clock::duration min_period{};
    std::optional<Clock::time_point> not_before;
  };
  std::vector<Slot> slots_;
};

}  // namespace pb::modbus
