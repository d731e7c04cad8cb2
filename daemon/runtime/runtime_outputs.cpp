// PanelRuntime's outputs: from a block value (or a dataref) to the device, resting at park
// while what they read is not fresh, releasing parked channels, the slewed stop, handover on
// reload, and what the live view and the recording see of them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "daemon/service/log.hpp"
#include "daemon/runtime/runtime_parts.hpp"
#include "io/number_text.hpp"
#include "io/rest_policy.hpp"

namespace pb::daemon {

namespace {
drivers::Clock::duration seconds(double s) {
  return std::chrono::duration_cast<drivers::Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

void PanelRuntime::update_output(Output& out, double t) {
  if (out.under_test) return;  // the console drives it until end_test()
  // Rest first, then the target: a target computed from values that are not all fresh is
  // recorded by a resting chain, never shown.
  rest_or_track(out, t);
  out.from_value = source_value(out);
  if (out.threshold) out.from_value = out.threshold->apply(out.from_value);
  out.chain.set_target(out.from_value, t);
  if (!out.waiting && out.chain.parked()) out.chain.unpark(t);
}

void PanelRuntime::rest_or_track(Output& out, double t) {
  out.waiting = must_wait(out);
  if (!out.waiting) return;  // unparked in update_output(), once the fresh target is set
  rest(out, t);
}

void PanelRuntime::rest(Output& out, double t) {
  bool stale = false;
  for (auto id : out.deps) stale = stale || fresh_.state(id) == Freshness::stale;
  const auto action = rest_action({.stopping = stopping_,
                                   .all_fresh = false,
                                   .any_stale = stale,
                                   .in_reload_grace = t < out.grace_until,
                                   .hold_when_stale = out.spec->hold_when_stale});
  if (action == RestAction::hold) out.chain.hold(t);
  else out.chain.park(t);
}

bool PanelRuntime::track(Output& out, double t) {
  // The common output (issue 28): nothing makes it rest, its chain moves straight to its target
  // and there is no lamp threshold or release to keep: update_output() then drive() come to
  // "the target's device value, written when it changed", which is one step here.
  if (!out.plain || out.under_test || !out.chain.tracks_directly() || must_wait(out)) return false;
  out.waiting = false;
  out.from_value = source_value(out);
  if (auto v = out.chain.track(out.from_value, t)) write(out, *v, t);
  if (devices_[out.device]->state == drivers::DeviceState::offline) out.released = false;
  return true;
}

void PanelRuntime::write(Output& out, double device_value, double t) {
  // A device that is not there still gets the latest value: it sends it when it is back (and
  // the runtime rewrites it then), never an older one.
  // A sim device records the write at t, the moment the slew moved the output to.
  if (options_.recorder) options_.recorder->set_moment(t);
  devices_[out.device]->driver->write(out.channel, device_value);
  if (options_.recorder) options_.recorder->set_moment(std::nullopt);
  out.released = false;
  mark_written(out.device);
}

void PanelRuntime::drive(Output& out, double t) {
  if (out.under_test) return;
  if (auto v = out.chain.advance(t)) write(out, *v, t);
  if (devices_[out.device]->state == drivers::DeviceState::offline) out.released = false;  // driven again on its return
  // `off_when_parked`: once the park value is reached, and `off_delay` later (the servo still
  // has to travel there), the device stops driving it: a servo with no pulse does not jitter
  // at rest, stepper coils go cold.
  if (!out.spec->off_when_parked) return;
  const bool resting = out.chain.parked() && !out.chain.settling() && out.chain.position_known();
  if (!resting || out.released) {
    out.release_at.reset();
  } else if (!out.release_at) {
    out.release_at = t + out.spec->off_delay;
    if (!stopping_) arm_release(*out.release_at);
  }
}

void PanelRuntime::mark_written(std::uint32_t device) {
  Device& d = *devices_[device];
  if (d.written) return;
  d.written = true;
  written_devices_.push_back(device);
}

void PanelRuntime::flush_writes() {
  // One change set per device per turn: the driver sends it whole (a frame with every signal).
  for (auto i : written_devices_) {
    devices_[i]->written = false;
    devices_[i]->driver->flush();
  }
  written_devices_.clear();
}

void PanelRuntime::arm_release(double at) {
  if (!release_timer_ || (release_armed_ && release_timer_at_ <= at)) return;
  release_armed_ = true;
  release_timer_at_ = at;
  release_timer_->expires_at(options_.epoch + seconds(at));
  release_timer_->async_wait([this, alive = alive_](const boost::system::error_code& ec) {
    if (ec || !*alive) return;
    release_armed_ = false;
    release_due(now());
  });
}

void PanelRuntime::release_due(double t) {
  std::optional<double> next;
  for (auto& out : outputs_) {
    if (!out->release_at) continue;
    if (*out->release_at > t) {
      next = next ? std::min(*next, *out->release_at) : *out->release_at;
      continue;
    }
    out->release_at.reset();
    Device& d = *devices_[out->device];
    if (d.state == drivers::DeviceState::offline) continue;
    d.driver->release(out->channel);
    out->released = true;
  }
  if (next && !stopping_) arm_release(*next);
}

void PanelRuntime::arm_grace(double at) {
  grace_timer_->expires_at(options_.epoch + seconds(at));
  grace_timer_->async_wait([this, alive = alive_](const boost::system::error_code& ec) {
    if (ec || !*alive || !started_) return;
    // The grace is over: what is still not measured parks like any output.
    for (std::uint32_t o = 0; o < outputs_.size(); ++o)
      if (outputs_[o]->waiting) touch(o);
    text_->touch_all();
    propagate();
  });
}

void PanelRuntime::arm_tick() {
  if (tick_armed_ || !tick_timer_) return;
  bool settling = stopping_;
  for (const auto& in : inputs_) settling = settling || (in->axis && in->axis->settling());
  for (const auto& out : outputs_) settling = settling || out->chain.settling();
  if (settling) request_tick();
}

void PanelRuntime::request_tick() {
  // Armed without scanning: the tick itself finds what settles (and re-arms only then), so
  // the per-sample path never walks every input and output.
  if (tick_armed_ || !tick_timer_) return;
  tick_armed_ = true;
  tick_timer_->expires_after(seconds(1.0 / options_.tick_hz));
  tick_timer_->async_wait([this, alive = alive_](const boost::system::error_code& ec) {
    if (ec || !*alive) return;
    tick_armed_ = false;
    tick();
  });
}

void PanelRuntime::tick() {
  const double t = now();
  for (auto& in : inputs_)
    if (in->axis && in->axis->settling())
      if (auto v = in->axis->advance(t)) publish(*in, *v);
  for (auto& out : outputs_)
    if (out->chain.settling()) drive(*out, t);
  flush_writes();
  if (stopping_) return stop_progress(t);
  arm_tick();
}

void PanelRuntime::stop() {
  if (!started_) return;
  begin_stop(0, {});
  finish_stop();
}

void PanelRuntime::begin_stop(double budget, std::function<void()> done) {
  if (!started_ || stopping_) return;
  // Park values are written last: the device rests where a stopped panel belongs, reached at
  // each output's own slew (a needle does not jump at stop), within the budget.
  end_all_tests();
  const double t = now();
  stopping_ = true;
  stop_phase_ = StopPhase::slewing;
  stop_done_ = std::move(done);
  stop_budget_ = budget;
  stop_deadline_ = t + budget;
  if (release_timer_) release_timer_->cancel();
  if (grace_timer_) grace_timer_->cancel();
  release_armed_ = false;
  if (options_.recorder) options_.recorder->record_note(t, nlohmann::json{{"stop", budget}}.dump());
  for (auto& out : outputs_) {
    out->release_at.reset();
    update_output(*out, t);
    drive(*out, t);
  }
  text_->park_all();  // displays show dashes, not the last number, once the panel stops
  flush_writes();
  stop_progress(t);
}

void PanelRuntime::stop_progress(double t) {
  if (!stopping_ || stop_phase_ != StopPhase::slewing) return;
  bool settling = false;
  for (const auto& out : outputs_) settling = settling || out->chain.settling();
  if (settling && t < stop_deadline_) {
    request_tick();
    return;
  }
  for (auto& out : outputs_) {
    if (!out->chain.settling()) continue;
    // Out of time: what is still on its way is written at park now, and named.
    log::warning("stop: output " + out->label + " did not reach park within " + number_text(stop_budget_) +
                 " s (stop_within:); written at park at once. Raise the panel's stop_within: or the output's slew:");
    out->chain.arrive(t);
    drive(*out, t);
  }
  flush_writes();
  // Every output is at park. Those with off_when_parked are still driven off_delay (the servo
  // travels there), then released; then the host may stop the drivers.
  stop_phase_ = StopPhase::releasing;
  double wait = 0;
  for (auto& out : outputs_)
    if (out->release_at) wait = std::max(wait, *out->release_at - t);
  auto finish = [this] {
    release_due(std::numeric_limits<double>::infinity());
    stop_phase_ = StopPhase::done;
    if (stop_done_) std::exchange(stop_done_, {})();
  };
  if (wait <= 0 || !stop_timer_) return finish();
  stop_timer_->expires_at(options_.epoch + seconds(t + wait));
  stop_timer_->async_wait([this, finish, alive = alive_](const boost::system::error_code& ec) {
    if (!ec && *alive && stopping_) finish();
  });
}

void PanelRuntime::finish_stop() {
  if (!started_) return;
  started_ = false;
  if (stopping_) {
    // A stop cut short (stop()): every output at park now, released where asked.
    const double t = now();
    for (auto& out : outputs_) {
      if (out->chain.settling()) out->chain.arrive(t);
      drive(*out, t);
    }
    flush_writes();
    release_due(std::numeric_limits<double>::infinity());
  }
  stopping_ = false;
  for (auto* timer : {tick_timer_.get(), release_timer_.get(), grace_timer_.get(), stop_timer_.get()})
    if (timer) timer->cancel();
  for (auto& d : devices_) d->driver->stop();
}

std::map<std::string, PanelRuntime::Position> PanelRuntime::handover() {
  end_all_tests();
  std::map<std::string, Position> positions;
  for (const auto& out : outputs_)
    if (out->chain.position_known()) positions[out->spec->to.text()] = {out->chain.position(), out->chain.device_value()};
  for (auto& d : devices_) d->driver->hand_over();  // a device may stay open for the next runtime's driver
  for (auto* timer : {tick_timer_.get(), release_timer_.get(), grace_timer_.get(), stop_timer_.get()})
    if (timer) timer->cancel();
  started_ = false;
  return positions;
}

void PanelRuntime::adopt_positions(const std::map<std::string, Position>& positions) {
  adopted_ = true;
  // A key held across the reload is not a press: it begins nothing (adopt_hold() carries on
  // what the previous panel held).
  for (auto& in : inputs_)
    if (in->hold) in->hold.emplace(/*armed=*/false);
  for (auto& out : outputs_)
    if (auto it = positions.find(out->spec->to.text()); it != positions.end())
      if (!out->chain.set_device_position(it->second.device)) out->chain.set_position(it->second.from);
}

}  // namespace pb::daemon
