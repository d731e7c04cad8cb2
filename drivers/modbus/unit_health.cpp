#include "drivers/modbus/unit_health.hpp"

#include <algorithm>

namespace pb::modbus {

UnitHealth::UnitHealth(const HealthPolicy& p) : policy_(p), backoff_(p.backoff_initial, p.backoff_max) {}

UnitHealth::State UnitHealth::state() const {
  if (offline_) return State::offline;
  if (failures_ > 0 || !refused_.empty()) return State::degraded;
  return State::online;
}

bool UnitHealth::may_exchange(Clock::time_point now) const { return !offline_ || now >= retry_at_; }

void UnitHealth::on_success(std::uint32_t request, Clock::time_point) {
  offline_ = false;
  failures_ = 0;
  backoff_.reset();
  retry_at_ = Clock::time_point::min();
  refused_.erase(request);
}

void UnitHealth::on_failure(Clock::time_point now) {
  ++failures_;
  if (failures_ >= policy_.offline_after) offline_ = true;
  if (offline_) retry_at_ = now + backoff_.next();
}

void UnitHealth::on_exception(std::uint32_t request, Clock::time_point) {
  offline_ = false;
  failures_ = 0;
  backoff_.reset();
  retry_at_ = Clock::time_point::min();
  refused_.insert(request);
}

void UnitHealth::reset() {
  offline_ = true;
  failures_ = 0;
  backoff_.reset();
  retry_at_ = Clock::time_point::min();
  refused_.clear();
}

drivers::DeviceState combine_states(bool bus_up, const std::vector<drivers::DeviceState>& units) {
  using S = drivers::DeviceState;
  if (!bus_up || units.empty()) return bus_up ? S::online : S::offline;
  const bool all_offline = std::all_of(units.begin(), units.end(), [](S s) { return s == S::offline; });
  const bool all_online = std::all_of(units.begin(), units.end(), [](S s) { return s == S::online; });
  if (all_offline) return S::offline;
  return all_online ? S::online : S::degraded;
}

}  // namespace pb::modbus
