// PanelRuntime: the event flow. Samples -> inputs -> bus; one propagation per loop turn wakes
// the blocks that read what changed and the outputs bound to them; a timer runs only while an
// input is smoothing or an output is slewing.
#include <boost/asio/post.hpp>
#include <algorithm>
#include <cmath>
#include <limits>

#include "daemon/log.hpp"
#include "daemon/runtime_parts.hpp"

namespace pb::daemon {

PanelRuntime::PanelRuntime() = default;

PanelRuntime::~PanelRuntime() { *alive_ = false; }

double PanelRuntime::now() const {
  return std::chrono::duration<double>(drivers::Clock::now() - options_.epoch).count();
}

std::string RuntimeStatus::line() const {
  std::string s = "devices " + std::to_string(devices_online) + "/" + std::to_string(devices_total) + " online, " +
                  std::to_string(datarefs) + " datarefs";
  if (!sim_live) s += ", sim stale";
  s += ", last error: " + (last_error.empty() ? std::string("none") : last_error);
  return s;
}

void PanelRuntime::start() {
  tick_timer_ = std::make_unique<boost::asio::steady_timer>(*loop_);
  release_timer_ = std::make_unique<boost::asio::steady_timer>(*loop_);
  // Samples that drivers deliver while starting land on the bus; the full evaluation below
  // then covers them (nothing is driven before it, so no output writes a stale first value).
  for (auto& d : devices_) d->driver->start(*loop_, *d);
  started_ = true;
  // The first evaluation: every block and every output, so the gauges show the panel's state
  // before the first sample arrives.
  const double t = now();
  evaluator_->evaluate_all(bus_.values());
  bus_.clear_changed();
  for (auto& out : outputs_) update_output(*out, t);
  repark_all(t);
}

void PanelRuntime::on_sample(Device& d, drivers::ChannelId ch, double value, drivers::Clock::time_point when) {
  if (ch >= d.routes.size()) return;
  d.raw[ch] = value;
  // The device's own time stamp: filters see when the value was measured, and the hot path
  // reads no clock.
  const double t = std::chrono::duration<double>(when - options_.epoch).count();
  bool refreshed = false;
  for (const auto& route : d.routes[ch]) {
    Input& in = *inputs_[route.input];
    in.raw = value;
    refreshed = refreshed || in.stale;
    in.stale = false;
    std::optional<double> v;
    const bool press = value != 0;
    const bool edge = press && !in.pressed[route.role];
    in.pressed[route.role] = press;
    if (in.axis) {
      v = in.axis->on_sample(value, t);
    } else if (in.toggle_or_switch) {
      const bool was_active = in.toggle_or_switch->active(route.role);
      v = in.toggle_or_switch->on_channel(route.role, value, t);
      // A toggle that follows the sim has no position of its own: only a press changes it.
      // Its first report (the idle value) would overwrite the sim's state at every start.
      const bool pressed_now = !was_active && in.toggle_or_switch->active(route.role);
      if (in.follows_sim && link_ && in.spec->kind == config::InputKind::toggle && !pressed_now) v.reset();
    } else if (in.encoder) {
      if (route.role < 2) v = in.encoder->on_line(static_cast<int>(route.role), press, t);
      else if (edge) v = route.role == 2 ? in.encoder->on_up(t) : in.encoder->on_down(t);
    } else if (edge && link_) {
      link_->send_command(in.spec->command);
    }
    if (v) publish(in, *v);
    if (in.axis && in.axis->settling()) request_tick();
  }
  if (refreshed && started_) {  // fresh again: the outputs it feeds slew back
    repark_all(t);
  }
}

void PanelRuntime::on_stale(Device& d, drivers::ChannelId ch) {
  // The input holds its last value on the bus, but the outputs it feeds park (or hold, per
  // output) until a fresh sample comes: a needle never shows a value nobody measured.
  if (ch >= d.routes.size() || !started_) return;
  bool changed = false;
  for (const auto& route : d.routes[ch]) {
    changed = changed || !inputs_[route.input]->stale;
    inputs_[route.input]->stale = true;
  }
  if (!changed) return;
  const double t = now();
  repark_all(t);
}

void PanelRuntime::on_device_state(Device& d, drivers::DeviceState s, std::string_view why) {
  const auto before = d.state;
  d.state = s;
  d.reason = std::string(why);
  // Devices begin offline: the first report is logged even when it says offline (a device
  // missing at start must say why), later ones only when the state changes.
  const bool first = !d.reported;
  d.reported = true;
  if (before == s && !first) return;
  if (s == drivers::DeviceState::offline) {
    last_error_ = "device " + d.name + " offline: " + d.reason;
    log::warning(last_error_);
  } else {
    log::info("device " + d.name + " " + drivers::to_string(s) + ": " + d.reason);
  }
  if (!started_) return;
  const double t = now();
  // A device that comes back is rewritten from where its outputs are (no jump, no lost state).
  if (s != drivers::DeviceState::offline && before == drivers::DeviceState::offline)
    for (auto& out : outputs_)
      if (devices_[out->device].get() == &d && out->chain.position_known()) out->chain.set_position(out->chain.position());
  repark_all(t);
}

void PanelRuntime::publish(Input& in, double value) {
  in.value = value;
  if (in.dataref == kNoDataref) return;
  if (bus_.set(in.dataref, value)) {
    if (link_) {
      link_->write_dataref(names_->name(in.dataref), value);
      if (in.follows_sim) in.sent = value, in.sent_at = now();
    }
    schedule_propagate();
  }
}

void PanelRuntime::follow_sim(Input& in, double value) {
  // X-Plane sends floats: compare in float, or 0.1 would never equal its own echo.
  auto same = [](double a, double b) { return static_cast<float>(a) == static_cast<float>(b); };
  if (in.sent) {
    if (same(value, *in.sent)) {  // the sim has what we sent
      in.sent.reset();
      return;
    }
    if (now() - in.sent_at < kFollowGrace) return;  // an older value still in flight
    in.sent.reset();
  }
  if (same(value, in.value)) return;
  if (in.toggle_or_switch) in.toggle_or_switch->set_value(value);
  if (in.encoder) in.encoder->set_value(value);
  in.value = in.encoder ? in.encoder->value() : value;  // an encoder clamps or wraps it
  if (bus_.set(in.dataref, in.value)) schedule_propagate();  // not sent back: it came from there
}

void PanelRuntime::on_sim_value(DatarefId id, double value) {
  if (id < follower_.size() && follower_[id] != kNone) return follow_sim(*inputs_[follower_[id]], value);
  if (id >= sim_sourced_.size() || !sim_sourced_[id]) return;  // only what the sim owns
  if (bus_.set(id, value)) schedule_propagate();
}

void PanelRuntime::on_sim_value(std::string_view name, double value) {
  if (auto id = names_->find(name)) on_sim_value(*id, value);
}

void PanelRuntime::on_sim_state(bool live, std::string_view why) {
  if (live == sim_live_) return;
  sim_live_ = live;
  if (!live) last_error_ = "sim stale: " + std::string(why);
  if (!started_) return;
  const double t = now();
  repark_all(t);
}

void PanelRuntime::schedule_propagate() {
  if (propagate_posted_ || !started_) return;
  propagate_posted_ = true;
  boost::asio::post(*loop_, [this, alive = alive_] {
    if (*alive) propagate();
  });
}

void PanelRuntime::propagate() {
  propagate_posted_ = false;
  const auto changed = bus_.changed();
  if (changed.empty()) return;
  const double t = now();
  touched_.clear();
  auto touch = [&](std::uint32_t o) {
    if (!touched_flag_[o]) {
      touched_flag_[o] = 1;
      touched_.push_back(o);
    }
  };
  for (auto b : evaluator_->evaluate_changed(changed, bus_.values()))
    for (auto o : outputs_of_block_[b]) touch(o);
  for (auto id : changed)
    for (auto o : bus_.subscribers(id)) touch(o);
  bus_.clear_changed();
  bool settling = false;
  for (auto o : touched_) {
    touched_flag_[o] = 0;
    update_output(*outputs_[o], t);
    drive(*outputs_[o], t);
    settling = settling || outputs_[o]->chain.settling();
  }
  if (settling) request_tick();
}

double PanelRuntime::source_value(const Output& out) const {
  if (out.animation == kNone) return bus_.get(out.dataref);
  const auto& ev = *evaluator_;
  switch (out.spec->source) {
    case config::OutputSource::rotation: return ev.rotation_about(out.block, out.axis);
    case config::OutputSource::translation: return ev.translation_along(out.block, out.axis);
    case config::OutputSource::visible: return ev.visible(out.block) ? 1.0 : 0.0;
    case config::OutputSource::dataref: break;
  }
  return bus_.get(out.dataref);
}

void PanelRuntime::update_output(Output& out, double t) {
  out.from_value = source_value(out);
  if (out.threshold) out.from_value = out.threshold->apply(out.from_value);
  out.chain.set_target(out.from_value, t);
}

void PanelRuntime::drive(Output& out, double t) {
  auto v = out.chain.advance(t);
  Device& d = *devices_[out.device];
  // A device that is not there loses the write; set_position() on its return rewrites it.
  if (d.state == drivers::DeviceState::offline) {
    out.released = false;  // a device that returns is driven again, then released again
    return;
  }
  if (v) {
    d.driver->write(out.channel, *v);
    out.released = false;
  }
  // `off_when_parked`: once the park value is reached, and `off_delay` later (the servo still
  // has to travel there), the device stops driving it: a servo with no pulse does not jitter
  // at rest, stepper coils go cold.
  if (!out.spec->off_when_parked) return;
  const bool resting = out.chain.parked() && !out.chain.settling() && out.chain.position_known();
  if (!resting || out.released) {
    out.release_at.reset();
  } else if (!out.release_at) {
    out.release_at = t + out.spec->off_delay;
    arm_release(*out.release_at);
  }
}

void PanelRuntime::arm_release(double at) {
  if (!release_timer_ || (release_armed_ && release_timer_at_ <= at)) return;
  release_armed_ = true;
  release_timer_at_ = at;
  release_timer_->expires_at(options_.epoch + std::chrono::duration_cast<drivers::Clock::duration>(
                                                  std::chrono::duration<double>(at)));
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
  if (next) arm_release(*next);
}

void PanelRuntime::repark_all(double t) {
  refresh_parking(t);
  for (auto& out : outputs_) drive(*out, t);
  arm_tick();
}

void PanelRuntime::refresh_parking(double t) {
  for (auto& out : outputs_) {
    bool stale = out->sim_dependent && !sim_live_;
    for (auto d : out->source_devices) stale = stale || devices_[d]->state == drivers::DeviceState::offline;
    for (auto i : out->source_inputs) stale = stale || inputs_[i]->stale;
    if (stale && !out->spec->hold_when_stale && !out->chain.parked()) out->chain.park(t);
    else if (!stale && out->chain.parked()) out->chain.unpark(t);
  }
}

void PanelRuntime::arm_tick() {
  if (tick_armed_ || !tick_timer_) return;
  bool settling = false;
  for (const auto& in : inputs_) settling = settling || (in->axis && in->axis->settling());
  for (const auto& out : outputs_) settling = settling || out->chain.settling();
  if (settling) request_tick();
}

void PanelRuntime::request_tick() {
  // Armed without scanning: the tick itself finds what settles (and re-arms only then), so
  // the per-sample path never walks every input and output.
  if (tick_armed_ || !tick_timer_) return;
  tick_armed_ = true;
  tick_timer_->expires_after(std::chrono::duration_cast<drivers::Clock::duration>(
      std::chrono::duration<double>(1.0 / options_.tick_hz)));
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
  arm_tick();
}

void PanelRuntime::stop() {
  begin_stop();
  finish_stop();
}

double PanelRuntime::begin_stop() {
  if (!started_) return 0;
  // Park values are written last: the device rests where a stopped panel belongs. The park
  // is written at once (no slew): a stopping service cannot wait for needles.
  const double t = now();
  started_ = false;  // nothing propagates or settles from here on
  if (tick_timer_) tick_timer_->cancel();
  if (release_timer_) release_timer_->cancel();
  release_armed_ = false;
  double wait = 0;
  for (auto& out : outputs_) {
    out->chain.park(t);
    drive(*out, t + 3600.0);
    if (out->release_at) wait = std::max(wait, out->spec->off_delay);
  }
  stopping_ = true;
  return wait;
}

void PanelRuntime::finish_stop() {
  if (!stopping_) return;
  stopping_ = false;
  release_due(std::numeric_limits<double>::infinity());  // every release still due, now
  if (release_timer_) release_timer_->cancel();
  for (auto& d : devices_) d->driver->stop();
}

std::map<std::string, PanelRuntime::Position> PanelRuntime::handover() {
  std::map<std::string, Position> positions;
  for (const auto& out : outputs_)
    if (out->chain.position_known())
      positions[out->spec->to.text()] = {out->chain.position(), out->chain.device_value()};
  for (auto& d : devices_) d->driver->hand_over();  // a device may stay open for the next runtime
  if (tick_timer_) tick_timer_->cancel();
  if (release_timer_) release_timer_->cancel();
  started_ = false;
  return positions;
}

void PanelRuntime::adopt_positions(const std::map<std::string, Position>& positions) {
  for (auto& out : outputs_)
    if (auto it = positions.find(out->spec->to.text()); it != positions.end())
      if (!out->chain.set_device_position(it->second.device)) out->chain.set_position(it->second.from);
}

std::vector<std::string> PanelRuntime::sim_datarefs() const {
  std::vector<std::string> out;
  for (DatarefId id = 0; id < sim_sourced_.size(); ++id)
    if (sim_sourced_[id]) out.push_back(names_->name(id));
  return out;
}

std::vector<std::string> PanelRuntime::followed_datarefs() const {
  std::vector<std::string> out;
  for (const auto& in : inputs_)
    if (in->follows_sim) out.push_back(names_->name(in->dataref));
  return out;
}

std::vector<std::string> PanelRuntime::local_datarefs() const {
  std::vector<std::string> out;
  for (const auto& in : inputs_)
    if (in->dataref != kNoDataref) out.push_back(names_->name(in->dataref));
  return out;
}

RuntimeStatus PanelRuntime::status() const {
  RuntimeStatus s;
  s.devices_total = devices_.size();
  for (const auto& d : devices_) s.devices_online += d->state != drivers::DeviceState::offline;
  s.datarefs = names_->size();
  s.sim_live = sim_live_;
  s.last_error = last_error_;
  return s;
}

drivers::Driver* PanelRuntime::device(std::string_view name) const {
  for (const auto& d : devices_)
    if (d->name == name) return d->driver.get();
  return nullptr;
}

RuntimeView PanelRuntime::view() const {
  RuntimeView v;
  for (const auto& in : inputs_) v.inputs.push_back({in->label, in->raw, in->value, ""});
  for (DatarefId id = 0; id < names_->size(); ++id) v.datarefs.push_back({names_->name(id), bus_.get(id), 0, ""});
  for (const auto& a : animations_) {
    const auto b = a->block();
    const auto axis = evaluator_->default_axis(b);
    v.blocks.push_back({a->spec->name + " (line " + std::to_string(model_->blocks[b].line) + ")",
                        axis ? evaluator_->rotation_about(b, *axis) : 0.0, evaluator_->visible(b) ? 1.0 : 0.0, ""});
  }
  for (const auto& out : outputs_)
    v.outputs.push_back({out->label, out->from_value, out->chain.device_value(), out->chain.parked() ? "parked" : ""});
  for (const auto& d : devices_) v.devices.push_back({d->name, 0, 0, drivers::to_string(d->state)});
  return v;
}

}  // namespace pb::daemon
