#include "bus/freshness.hpp"

namespace pb {

namespace {
// A dataref with no source lives in an epoch that never ends: once measured, it stays fresh.
constexpr std::uint32_t kSourcelessEpoch = 1;
}  // namespace

const char* to_string(Freshness f) {
  switch (f) {
    case Freshness::unknown: return "unknown";
    case Freshness::fresh: return "fresh";
    case Freshness::stale: return "stale";
  }
  return "unknown";
}

void FreshnessTable::resize(std::size_t n) {
  if (n <= stamp_.size()) return;
  stamp_.resize(n, 0);
  source_.resize(n, kNoSource);
}

FreshnessTable::SourceId FreshnessTable::add_source() {
  epoch_.push_back(1);
  live_.push_back(0);
  return static_cast<SourceId>(epoch_.size() - 1);
}

void FreshnessTable::assign(DatarefId id, SourceId s) {
  if (id >= stamp_.size()) resize(static_cast<std::size_t>(id) + 1);
  if (fresh(id) && source_[id] != kNoSource) --live_[source_[id]];
  source_[id] = s < epoch_.size() ? s : kNoSource;
  stamp_[id] = 0;  // what the old source measured says nothing about the new one
}

bool FreshnessTable::freshen(DatarefId id) {
  if (id >= stamp_.size()) return false;
  const SourceId s = source_[id];
  const std::uint32_t now = s == kNoSource ? kSourcelessEpoch : epoch_[s];
  if (stamp_[id] == now) return false;
  stamp_[id] = now;
  if (s != kNoSource) ++live_[s];
  return true;
}

bool FreshnessTable::outage(SourceId s) {
  if (s >= epoch_.size()) return false;
  ++epoch_[s];
  const bool had_fresh = live_[s] > 0;
  live_[s] = 0;
  return had_fresh;
}

Freshness FreshnessTable::state(DatarefId id) const {
  if (id >= stamp_.size() || stamp_[id] == 0) return Freshness::unknown;
  const SourceId s = source_[id];
  const std::uint32_t now = s == kNoSource ? kSourcelessEpoch : epoch_[s];
  return stamp_[id] == now ? Freshness::fresh : Freshness::stale;
}

}  // namespace pb
