#include "drivers/modbus/write_queue.hpp"

#include <algorithm>

namespace pb::modbus {

WriteQueue::WriteQueue(std::vector<Clock::duration> min_periods) {
  slots_.resize(min_periods.size());
  for (std::size_t i = 0; i < slots_.size(); ++i) slots_[i].min_period = min_periods[i];
}

void WriteQueue::set(std::size_t output, const RawValue& value) { slots_.at(output).desired = value; }

bool WriteQueue::pending(std::size_t output) const {
  const auto& s = slots_.at(output);
  return s.desired && s.desired != s.on_device;
}

std::optional<RawValue> WriteQueue::settled(std::size_t output) const {
  const auto& s = slots_.at(output);
  if (!s.on_device || s.desired != s.on_device) return std::nullopt;
  return s.on_device;
}

bool WriteQueue::any_pending() const {
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (pending(i)) return true;
  return false;
}

std::vector<std::size_t> WriteQueue::due(Clock::time_point now) const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < slots_.size(); ++i)
    if (pending(i) && (!slots_[i].not_before || *slots_[i].not_before <= now)) out.push_back(i);
  return out;
}

std::optional<WriteQueue::Clock::time_point> WriteQueue::next_due() const {
  std::optional<Clock::time_point> best;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const auto t = due_at(i);
    if (t && (!best || *t < *best)) best = t;
  }
  return best;
}

std::optional<WriteQueue::Clock::time_point> WriteQueue::due_at(std::size_t output) const {
  if (!pending(output)) return std::nullopt;
  return slots_[output].not_before.value_or(Clock::time_point::min());
}

void WriteQueue::written(std::size_t output, const RawValue& value, Clock::time_point now) {
  auto& s = slots_.at(output);
  s.on_device = value;
  s.not_before = now + s.min_period;
}

void WriteQueue::failed(std::size_t output, Clock::time_point now, Clock::duration retry_after) {
  auto& s = slots_.at(output);
  const auto t = now + std::max(retry_after, s.min_period);
  if (!s.not_before || *s.not_before < t) s.not_before = t;
}

void WriteQueue::forget_device() {
  for (auto& s : slots_) s.on_device.reset();
}

}  // namespace pb::modbus
