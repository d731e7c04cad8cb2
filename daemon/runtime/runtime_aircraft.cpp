// PanelRuntime and `aircraft:`: the animations that change with the aircraft X-Plane has
// loaded. Every aircraft's animations are in the one model from the start; a switch only
// chooses, per output, which of them it reads, and holds the output at park until each sim
// value it reads has come again, so nothing computed with the old aircraft's animation (or
// with a value from before the switch) reaches a device.
#include "daemon/runtime/runtime_parts.hpp"
#include "daemon/service/log.hpp"

namespace pb::daemon {

void PanelRuntime::set_aircraft(const std::optional<std::string>& icao) {
  if (!follows_aircraft()) return;
  int k = kAircraftUnknown;
  if (icao) {
    k = kAircraftUnlisted;
    for (std::size_t i = 0; i < panel_->aircraft.size(); ++i)
      if (panel_->aircraft[i].icao == *icao) k = static_cast<int>(i);
  }
  if (k == aircraft_) return;
  aircraft_ = k;
  std::string moved, resting;
  for (std::uint32_t o = 0; o < outputs_.size(); ++o) {
    auto& out = *outputs_[o];
    if (out.variants.empty()) continue;
    const std::uint32_t v = k == kAircraftUnknown ? kNone : k == kAircraftUnlisted ? 0 : out.variant_of[k];
    if (v == out.variant) continue;  // this output reads the same animation under both
    touch(o);
    out.awaiting_aircraft = true;
    if (v == kNone) {
      out.variant = kNone;
      resting += (resting.empty() ? "" : ", ") + out.label;
      continue;
    }
    out.use(v);
    bool waits = false;
    for (auto id : out.deps) {
      if (id >= sim_sourced_.size() || !sim_sourced_[id]) continue;  // the panel's own values stay true
      waits = true;
      if (!awaiting_value_[id]) {
        awaiting_value_[id] = 1;
        ++awaiting_count_;
      }
    }
    out.awaiting_aircraft = waits;
    moved += (moved.empty() ? "" : ", ") + out.label;
  }
  awaiting_values_ = awaiting_count_ > 0;
  schedule_propagate();
  const std::string which = k >= 0 ? "the " + panel_->aircraft[static_cast<std::size_t>(k)].icao + " animations"
                                   : "the default animations (aircraft: does not list " + icao.value_or("") + ")";
  if (!moved.empty())
    log::info("aircraft " + icao.value_or("") + ": " + moved + " from " + which +
              ", at park until X-Plane's next values");
  if (!resting.empty())
    log::info("aircraft not known (sim/aircraft/view/acf_ICAO): " + resting + " at park until it is");
}

void PanelRuntime::arrived_after_switch(DatarefId id) {
  if (id >= awaiting_value_.size() || !awaiting_value_[id]) return;
  awaiting_value_[id] = 0;
  awaiting_values_ = --awaiting_count_ > 0;
  for (const auto& r : readers_.of(id)) {
    if (r.kind != DatarefReaders::Kind::output) continue;
    auto& out = *outputs_[r.index];
    if (!out.awaiting_aircraft || out.variant == kNone) continue;
    bool waits = false;
    for (auto d : out.deps) waits = waits || awaiting_value_[d];
    if (waits) continue;
    out.awaiting_aircraft = false;
    touch(r.index);
    schedule_propagate();
  }
}

}  // namespace pb::daemon
