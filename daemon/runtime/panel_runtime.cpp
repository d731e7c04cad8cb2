// PanelRuntime: the event flow. Samples -> inputs -> bus (and freshness); one propagation per
// loop turn wakes the blocks that read what changed and the outputs bound to them, and the
// outputs whose dependencies freshened or went stale; a timer runs only while an input is
// smoothing or an output is slewing. Outputs themselves: runtime_outputs.cpp.
#include <boost/asio/post.hpp>
#include <algorithm>
#include <cmath>

#include "daemon/service/log.hpp"
#include "daemon/runtime/runtime_parts.hpp"
#include "diag/plural.hpp"

namespace pb::daemon {

PanelRuntime::PanelRuntime() = default;

PanelRuntime::~PanelRuntime() { *alive_ = false; }

double PanelRuntime::now() const {
  return std::chrono::duration<double>(drivers::Clock::now() - options_.epoch).count();
}

std::string RuntimeStatus::line(std::string_view sim_link, std::string_view share_link) const {
  std::string s = "devices " + std::to_string(devices_online) + "/" + std::to_string(devices_total) + " online, " +
                  count_of(datarefs, "dataref");
  if (!sim_link.empty()) s += ", X-Plane " + std::string(sim_link);
  else if (!sim_live) s += ", sim stale";
  if (!share_link.empty()) s += ", MQTT " + std::string(share_link);
  s += ", last error: " + (last_error.empty() ? std::string("none") : last_error);
  return s;
}

void PanelRuntime::wire_freshness() {
  fresh_.resize(names_->size());
  for (auto& in : inputs_) {
    if (in->dataref == kNoDataref) continue;
    // A held input (toggle, encoder) has no outage: its state is the panel's, not measured.
    in->source = in->held ? FreshnessTable::kNoSource : fresh_.add_source();
    fresh_.assign(in->dataref, in->source);
  }
  sim_source_ = fresh_.add_source();
  // The texts come their own way (each element over UDP, or the Web API): their own source.
  text_source_ = fresh_.add_source();
  for (DatarefId id = 0; id < sim_sourced_.size(); ++id)
    if (sim_sourced_[id]) fresh_.assign(id, is_text(id) ? text_source_ : sim_source_);
  // Each taken dataref is its own source: its publisher, the broker, its confirmation in time.
  for (auto id : takes_) {
    take_sources_.push_back(fresh_.add_source());
    fresh_.assign(id, take_sources_.back());
  }
}

void PanelRuntime::start() {
  tick_timer_ = std::make_unique<boost::asio::steady_timer>(*loop_);
  release_timer_ = std::make_unique<boost::asio::steady_timer>(*loop_);
  grace_timer_ = std::make_unique<boost::asio::steady_timer>(*loop_);
  stop_timer_ = std::make_unique<boost::asio::steady_timer>(*loop_);
  const double t0 = now();
  record_outputs(t0);
  // What the panel holds itself is known from the start: a toggle is off until pressed, an
  // encoder at its start value. One that follows the sim waits for the sim's value (or a press).
  for (auto& in : inputs_)
    if (in->held && in->dataref != kNoDataref && !(in->follows_sim && options_.sim_link)) measured(*in);
  // Samples that drivers deliver while starting land on the bus; the full evaluation below
  // then covers them (nothing is driven before it).
  for (auto& d : devices_) d->driver->start(*loop_, *d);
  started_ = true;
  // The first evaluation: every block and every output. Outputs whose values are not measured
  // yet rest at park (or write nothing).
  const double t = now();
  if (adopted_)
    for (auto& out : outputs_)
      if (out->chain.position_known()) out->grace_until = t + kReloadGrace;
  if (adopted_) arm_grace(t + kReloadGrace);
  evaluator_->evaluate_all(bus_.values());
  bus_.clear_changed();
  for (auto& out : outputs_) {
    update_output(*out, t);
    drive(*out, t);
  }
  if (adopted_) text_->hold_until(t + kReloadGrace);
  text_->touch_all();
  text_->update(t);
  flush_writes();
  for (auto o : touched_) touched_flag_[o] = 0;  // what start-up freshened: covered above
  touched_.clear();
  arm_tick();
}

void PanelRuntime::on_sample(Device& d, drivers::ChannelId ch, double value, drivers::Clock::time_point when) {
  on_sample_at(d, ch, value, seconds_since_epoch(when));
}

double PanelRuntime::seconds_since_epoch(drivers::Clock::time_point when) const {
  // The device's own time stamp: filters see when the value was measured, and the hot path
  // reads no clock.
  return std::chrono::duration<double>(when - options_.epoch).count();
}

void PanelRuntime::on_sample_at(Device& d, drivers::ChannelId ch, double value, double t) {
  if (ch >= d.routes.size()) return;
  d.set_raw(ch, value);
  for (const auto& route : d.routes[ch]) {
    Input& in = *inputs_[route.input];
    in.raw = value;
    // Completes: the last channel it needed since the outage, a measurement.
    const auto step = in.roles->on_sample(route.role, value);
    std::optional<double> v;
    if (in.axis) {
      // After an outage the filter starts again: nothing from before it is blended in, and
      // the first value is reported whatever min_change says.
      if (step.completes) in.axis->restart();
      v = in.axis->on_sample(value, t);
    } else if (in.toggle_or_switch) {
      const bool was_active = in.toggle_or_switch->active(route.role);
      v = in.toggle_or_switch->on_channel(route.role, value, t);
      const bool pressed_now = !was_active && in.toggle_or_switch->active(route.role);
      if (follower_keeps_sims_state(in.follows_sim && link_, in.spec->kind == config::InputKind::toggle, pressed_now))
        v.reset();
    } else if (in.encoder) {
      if (route.role < 2) v = in.encoder->on_line(static_cast<int>(route.role), step.press, t);
      else if (step.edge) v = route.role == 2 ? in.encoder->on_up(t) : in.encoder->on_down(t);
    } else {
      on_command_sample(in, step);
    }
    if (v) publish(in, *v);
    // A switch whose value did not change still measured it: the bus holds what it read.
    if (step.completes) measured(in);
    if (in.axis && in.axis->settling()) request_tick();
  }
}

void PanelRuntime::on_samples(Device& d, std::span<const drivers::Sample> batch, drivers::Clock::time_point when) {
  Batch scope(*this);
  // Folded: a channel only axes read that comes again later in the batch is applied there
  // (an axis's value is its latest; a switch or an encoder needs every edge).
  for (std::uint32_t i = 0; i < batch.size(); ++i)
    if (batch[i].channel < d.last_in_batch.size()) d.last_in_batch[batch[i].channel] = i;
  const double t = seconds_since_epoch(when);  // one time stamp, the batch's
  for (std::uint32_t i = 0; i < batch.size(); ++i) {
    const auto ch = batch[i].channel;
    if (ch < d.foldable.size() && d.foldable[ch] && d.last_in_batch[ch] != i) continue;
    on_sample_at(d, ch, batch[i].value, t);
  }
}

void PanelRuntime::end_batch() {
  if (--batch_depth_ > 0 || !propagate_wanted_) return;
  propagate_wanted_ = false;
  if (started_) propagate();
}

void PanelRuntime::on_stale(Device& d, drivers::ChannelId ch) {
  // The input holds its last value on the bus, but the outputs it feeds park (or hold, per
  // output) until a fresh sample comes: a needle never shows a value nobody measured.
  if (ch >= d.routes.size()) return;
  for (const auto& route : d.routes[ch]) input_outage(*inputs_[route.input]);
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
    if (bind_all_) bind_channels_of(d);  // the console: what a device lists once it is online
  }
  if (s == drivers::DeviceState::offline && before != drivers::DeviceState::offline)
    for (auto i : d.inputs) input_outage(*inputs_[i]);
  if (!started_) return;
  // A device that comes back is rewritten from where its outputs are (no jump, no lost state).
  if (s != drivers::DeviceState::offline && before == drivers::DeviceState::offline) {
    const double t = now();
    for (std::uint32_t i = 0; i < devices_.size(); ++i)
      if (devices_[i].get() == &d) text_->touch_device(i);
    schedule_propagate();
    for (std::uint32_t o = 0; o < outputs_.size(); ++o) {
      Output& out = *outputs_[o];
      if (devices_[out.device].get() != &d || !out.chain.position_known()) continue;
      out.chain.set_position(out.chain.position());
      drive(out, t);
    }
    flush_writes();
    arm_tick();
  }
}

void PanelRuntime::on_device_fault(Device& d, std::string_view what) {
  // The driver rate-limits each kind of fault; every one it reports is news (the state alone
  // would not say it: a device already degraded stays degraded).
  last_error_ = "device " + d.name + ": " + std::string(what);
  log::warning(last_error_);
}

void PanelRuntime::input_outage(Input& in) {
  if (in.hold) hold_action(in, in.hold->outage());
  if (in.held || in.dataref == kNoDataref) return;
  in.roles->outage();
  if (fresh_.outage(in.source)) outage_of(in.dataref);
}

void PanelRuntime::publish(Input& in, double value) {
  in.value = value;
  in.from_sim = false;
  if (in.dataref == kNoDataref) return;
  // What the panel holds itself is measured by every change of it.
  if (in.held) measured(in);
  if (!bus_.set(in.dataref, value)) return;
  // A value nobody measured is never sent (and with no link and no share there is nobody to send to).
  if ((link_ || share_) && fresh_.fresh(in.dataref)) send_to_sim(in);
  schedule_propagate();
}

void PanelRuntime::measured(Input& in) {
  if (!fresh_.measured(in.dataref)) return;
  // Fresh again (or for the first time): the sim learns it even when it did not change, so a
  // lever at rest since before the link or the outage is still sent once.
  send_to_sim(in);
  freshened(in.dataref);
}

void PanelRuntime::send_to_sim(Input& in) {
  if (share_ && give_of_[in.dataref] != kNone) share_->give(give_of_[in.dataref], bus_.get(in.dataref));
  if (!link_) return;
  link_->write_dataref(names_->name(in.dataref), bus_.get(in.dataref));
  if (in.follows_sim) in.sent = bus_.get(in.dataref), in.sent_at = now();
}

void PanelRuntime::send_shared_state() {
  if (!share_) return;
  for (std::size_t g = 0; g < gives_.size(); ++g)
    if (fresh_.fresh(gives_[g])) share_->give(g, bus_.get(gives_[g]));
}

void PanelRuntime::on_shared_value(std::size_t take, double value) {
  if (take >= takes_.size()) return;
  const DatarefId id = takes_[take];
  if (bus_.set(id, value)) schedule_propagate();
  if (fresh_.measured(id)) freshened(id);
}

void PanelRuntime::on_shared_stale(std::size_t take) {
  if (take >= takes_.size()) return;
  if (fresh_.outage(take_sources_[take])) outage_of(takes_[take]);
}

void PanelRuntime::send_local_state() {
  // A lever or a latching switch has a position the sim must learn; a toggle or an encoder that
  // follows the sim has none of its own: the sim's state is the truth (a heading bug at 270 stays
  // at 270 when the link comes up or X-Plane restarts), and only a press or a detent sends.
  for (const auto& in : inputs_)
    if (in->dataref != kNoDataref && !in->from_sim && !in->follows_sim && fresh_.fresh(in->dataref))
      send_to_sim(*in);
}

void PanelRuntime::freshened(DatarefId id) {
  record_freshness(id);
  for (const auto& r : readers_.of(id)) {
    if (r.kind == DatarefReaders::Kind::text) text_->touch_output(r.index);
    else touch(r.index);
  }
  schedule_propagate();
}

void PanelRuntime::outage_of(DatarefId id) {
  record_freshness(id);
  // The other panels learn it too: what they take from us is no longer true.
  if (share_ && id < give_of_.size() && give_of_[id] != kNone) share_->withdraw(give_of_[id]);
  // Parked now, not at the next propagation: a slew tick in between must not take another
  // step with a value that is no longer true.
  const double t = started_ ? now() : 0;
  for (const auto& r : readers_.of(id)) {
    if (r.kind == DatarefReaders::Kind::text) {
      text_->touch_output(r.index);
      continue;
    }
    if (started_) rest_or_track(*outputs_[r.index], t);
    touch(r.index);
  }
  schedule_propagate();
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
  if (!same(value, in.value) || !fresh_.fresh(in.dataref)) {
    if (in.toggle_or_switch) in.toggle_or_switch->set_value(value);
    if (in.encoder) in.encoder->set_value(value);
    in.value = in.encoder ? in.encoder->value() : value;  // an encoder clamps or wraps it
    in.from_sim = true;
    if (bus_.set(in.dataref, in.value)) schedule_propagate();  // not sent back: it came from there
  }
  if (fresh_.measured(in.dataref)) freshened(in.dataref);
}

void PanelRuntime::on_sim_value(DatarefId id, double value) {
  if (id < follower_.size() && follower_[id] != kNone) return follow_sim(*inputs_[follower_[id]], value);
  if (id >= sim_sourced_.size() || !sim_sourced_[id] || is_text(id)) return;  // only what the sim owns
  if (awaiting_values_) arrived_after_switch(id);
  if (bus_.set(id, value)) schedule_propagate();
  if (fresh_.measured(id)) freshened(id);
}

void PanelRuntime::on_sim_text(DatarefId id, std::string_view text) {
  if (!is_text(id) || !sim_sourced_[id]) return;
  if (texts_[id] != text) {
    texts_[id] = std::string(text);
    for (const auto& r : readers_.of(id))
      if (r.kind == DatarefReaders::Kind::text) text_->touch_output(r.index);
    schedule_propagate();
  }
  if (fresh_.measured(id)) freshened(id);
}

void PanelRuntime::on_sim_values(std::span<const std::pair<DatarefId, double>> values) {
  Batch scope(*this);
  for (const auto& [id, v] : values) on_sim_value(id, v);
}

void PanelRuntime::on_sim_value(std::string_view name, double value) {
  if (auto id = names_->find(name)) on_sim_value(*id, value);
}

void PanelRuntime::on_sim_state(bool live, std::string_view why) {
  const bool was = sim_live_;
  sim_live_ = live;
  // Going silent after data is a fault; waiting for X-Plane's first answer is not (a panel
  // started before X-Plane would otherwise show it as its last error for the whole run).
  if (!live && was) last_error_ = "sim stale: " + std::string(why);
  // Silence is an outage of everything the sim sends: those values stay stale until each
  // comes again (the first answer after an X-Plane restart is fresh, the last before it not).
  if (!live && was && fresh_.outage(sim_source_))
    for (DatarefId id = 0; id < sim_sourced_.size(); ++id)
      if (sim_sourced_[id] && !is_text(id)) outage_of(id);
}

void PanelRuntime::on_sim_texts_outage() {
  if (fresh_.outage(text_source_))
    for (DatarefId id = 0; id < text_length_.size(); ++id)
      if (is_text(id)) outage_of(id);
}

void PanelRuntime::post_propagate() {
  if (propagate_posted_ || !started_) return;
  propagate_posted_ = true;
  boost::asio::post(*loop_, [this, alive = alive_] {
    if (*alive) propagate();
  });
}

void PanelRuntime::propagate() {
  propagate_posted_ = false;
  const auto changed = bus_.changed();
  // The readers of a changed value: the texts showing it and the outputs whose value it is
  // (outputs through a block: the engine says which blocks moved, below).
  for (auto id : changed)
    for (const auto& r : readers_.woken_by(id)) {
      if (r.kind == DatarefReaders::Kind::text) text_->touch_output(r.index);
      else touch(r.index);
    }
  text_->update(now());
  if (changed.empty() && touched_.empty()) return flush_writes();  // what the texts wrote
  const double t = now();
  if (!changed.empty()) {
    for (auto b : evaluator_->evaluate_changed(changed, bus_.values()))
      for (auto o : outputs_of_block_[b]) touch(o);
    bus_.clear_changed();
  }
  bool settling = false;
  for (auto o : touched_) {
    touched_flag_[o] = 0;
    Output& out = *outputs_[o];
    if (track(out, t)) continue;  // it moved to its target: nothing settles
    update_output(out, t);
    drive(out, t);
    settling = settling || out.chain.settling();
  }
  touched_.clear();
  flush_writes();
  if (settling) request_tick();
}

}  // namespace pb::daemon
