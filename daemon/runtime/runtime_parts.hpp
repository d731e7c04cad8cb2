#pragma once
// The pieces a PanelRuntime is wired from (internal to the daemon).
#include <optional>

#include "daemon/runtime/panel_runtime.hpp"
#include "bus/freshness.hpp"
#include "io/input_roles.hpp"
#include "io/threshold.hpp"

namespace pb::daemon {

inline constexpr std::uint32_t kNone = 0xFFFFFFFFu;

// What the web console's learn sees of one bound input channel: how often it changed, and
// its extremes since the last learn_mark() (runtime_console.cpp). Kept only with the console.
struct ChannelStats {
  std::uint64_t changes = 0;  // since start
  std::uint64_t mark = 0;     // `changes` at the last learn_mark()
  double lo = 0, hi = 0;      // since the last learn_mark() (or its first sample)
  bool seen = false;
  void note(double before, double value) {
    if (!seen) {
      seen = true;
      lo = hi = value;
      return;
    }
    changes += value != before;
    lo = value < lo ? value : lo;
    hi = value > hi ? value : hi;
  }
};

struct PanelRuntime::Device final : drivers::DriverEvents {
  struct Route {
    std::uint32_t input = kNone;  // index into inputs_
    std::uint32_t role = 0;       // multi: position; encoder: 0 a, 1 b, 2 up, 3 down
  };
  PanelRuntime* runtime = nullptr;
  std::string name;
  std::unique_ptr<drivers::Driver> driver;
  drivers::DeviceState state = drivers::DeviceState::offline;
  std::string reason;
  bool reported = false;  // the driver has reported a state at least once
  bool written = false;   // written in this loop turn: flush() is due
  std::vector<std::vector<Route>> routes;  // per bound input channel
  std::vector<std::string> input_names;    // per bound input channel
  std::vector<double> raw;                 // last raw value per bound input channel
  std::vector<ChannelStats> stats;         // per bound input channel, with the console only
  std::vector<std::uint32_t> inputs;       // every input fed by this device, once each

  std::vector<char> foldable;              // per bound input channel: only axes read it
  std::vector<std::uint32_t> last_in_batch;  // scratch of on_samples: a channel's last index

  void set_raw(drivers::ChannelId ch, double value) {
    if (!stats.empty()) stats[ch].note(raw[ch], value);  // every change, even between two pushes
    raw[ch] = value;
  }

  void on_sample(drivers::ChannelId ch, double value, drivers::Clock::time_point t) override {
    runtime->on_sample(*this, ch, value, t);
  }
  void on_samples(std::span<const drivers::Sample> batch, drivers::Clock::time_point t) override {
    runtime->on_samples(*this, batch, t);
  }
  void on_stale(drivers::ChannelId ch) override { runtime->on_stale(*this, ch); }
  void on_state(drivers::DeviceState s, std::string_view why) override { runtime->on_device_state(*this, s, why); }
  void on_fault(std::string_view what) override { runtime->on_device_fault(*this, what); }
};

struct PanelRuntime::Input {
  const config::InputSpec* spec = nullptr;
  std::string label;
  DatarefId dataref = kNoDataref;
  std::optional<AxisInput> axis;
  std::optional<SwitchInput> toggle_or_switch;
  std::optional<EncoderInput> encoder;
  // Per role (a selector's positions, an encoder's lines): press edges, and which have reported
  // since the last outage (core/io/input_roles).
  std::optional<InputRoles> roles;
  // A command held while pressed (`hold: true`): when to begin and end it (core/io/held_command).
  std::optional<HeldCommand> hold;
  double raw = 0;
  double value = 0;
  // Freshness: the input's own source (its device going offline or its channel timing out is
  // an outage of it). Its dataref is measured again once every channel it reads has sampled
  // since the last outage (a selector needs all its positions: roles).
  FreshnessTable::SourceId source = FreshnessTable::kNoSource;
  // A toggle or an encoder holds its state in the panel (a press flips it, a detent counts):
  // it is not measured from the device, so a device outage does not make it stale.
  bool held = false;
  // Toggles and encoders follow the sim (a click in the 3-D cockpit moves the same dataref).
  bool follows_sim = false;
  // The last value sent to the sim and when: until the sim echoes it (or the grace time
  // passes) the sim's older value still in flight is not taken for a change.
  std::optional<double> sent;
  double sent_at = 0;
  bool from_sim = false;  // its value came from the sim (never sent back: the sim has it)
};

struct PanelRuntime::Animation {
  const config::AnimationSpec* spec = nullptr;
  obj8::BlockIndex base = 0;  // where its block 0 stands in the panel's combined model
  obj8::BlockIndex block() const { return base + spec->block; }  // the selected block, combined
};

struct PanelRuntime::Output {
  const config::OutputSpec* spec = nullptr;
  std::string label;
  OutputChain chain;
  std::uint32_t animation = kNone;
  obj8::BlockIndex block = obj8::kNoBlock;  // in the combined model
  obj8::Vec3 axis;
  obj8::RotationQuery rotation;  // rotation_about(block, axis), resolved at wiring (the hot path)
  DatarefId dataref = kNoDataref;
  std::uint32_t device = kNone;
  drivers::ChannelId channel = 0;
  // The datarefs its value is computed from (for a block: the commands that move what it
  // reads, on the block's chain). It shows park until every one of them is fresh.
  std::vector<DatarefId> deps;
  bool sim_dependent = false;                 // reads a dataref that comes from the sim
  double from_value = 0;
  bool waiting = true;                        // some dependency is unknown or stale
  // After a reload an adopted output holds where it is (instead of parking) until this time,
  // while its dependencies are still unknown: the new drivers' first samples are on their way.
  double grace_until = 0;
  std::optional<Threshold> threshold;         // a lamp lit above (or below) a level
  bool plain = false;                         // no threshold, no off_when_parked: see track()
  bool released = false;                      // release() sent since the last write
  std::optional<double> release_at;           // parked and still: when release() is due
  bool under_test = false;                    // the console drives it (runtime_console.cpp)
  double test_value = 0;                      // device units, while under_test
  // `aircraft:`: the animation it reads per aircraft. variants[0] is the default, one more per
  // aircraft that replaces its animation; variant_of[k] is aircraft k's (cfg.aircraft order).
  // Empty for an output no aircraft changes. The variant in use is copied into animation,
  // block, axis, rotation and deps, so the hot path reads one set of fields.
  struct Variant {
    std::uint32_t animation = kNone;
    obj8::BlockIndex block = obj8::kNoBlock;
    obj8::Vec3 axis;
    obj8::RotationQuery rotation;
    std::vector<DatarefId> deps;
  };
  std::vector<Variant> variants;
  std::vector<std::uint32_t> variant_of;
  std::uint32_t variant = kNone;              // in use; kNone: the aircraft is not known
  // Rests at park: the aircraft is not known yet, or a sim value it reads has not come since
  // the aircraft changed (no value computed with another aircraft's animation is shown).
  bool awaiting_aircraft = false;
  void use(std::uint32_t v) {
    const auto& x = variants[v];
    variant = v;
    animation = x.animation;
    block = x.block;
    axis = x.axis;
    rotation = x.rotation;
    deps = x.deps;
  }
  explicit Output(OutputParams p) : chain(std::move(p)) {}
};

// Inline: asked on every change an output reads (issue 28).
inline bool PanelRuntime::must_wait(const Output& out) const {
  return stopping_ || out.awaiting_aircraft || !fresh_.all_fresh(out.deps);
}

// Inline: an output's value on every change it reads (issue 28).
inline double PanelRuntime::source_value(const Output& out) const {
  if (out.animation == kNone) return bus_.get(out.dataref);
  const auto& ev = *evaluator_;
  switch (out.spec->source) {
    case config::OutputSource::rotation: return ev.rotation_of(out.rotation);
    case config::OutputSource::translation: return ev.translation_along(out.block, out.axis);
    case config::OutputSource::visible: return ev.visible(out.block) ? 1.0 : 0.0;
    case config::OutputSource::dataref: break;
  }
  return bus_.get(out.dataref);
}

}  // namespace pb::daemon
