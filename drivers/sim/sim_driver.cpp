#include "drivers/sim/sim_driver.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "drivers/sim/sim_generator.hpp"

namespace pb::sim {

using drivers::BindResult;
using drivers::ChannelId;
using drivers::DeviceState;

std::optional<std::vector<ReplayLine>> read_replay(const std::string& path, std::string* why) {
  std::ifstream in(path);
  if (!in) {
    *why = "cannot read replay file " + path;
    return std::nullopt;
  }
  std::vector<ReplayLine> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("t") || !j["t"].is_number() || !j.contains("channel") ||
        !j["channel"].is_string() || !j.contains("value") || !j["value"].is_number()) {
      *why = path + ":" + std::to_string(n) + ": expected {\"t\":SECONDS,\"channel\":\"NAME\",\"value\":NUMBER}";
      return std::nullopt;
    }
    out.push_back({j["t"].get<double>(), j["channel"].get<std::string>(), j["value"].get<double>()});
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  return out;
}

SimDriver::SimDriver(std::string name, SimSettings settings, SimContext context)
    : name_(std::move(name)),
      settings_(std::move(settings)),
      context_(std::move(context)),
      pacer_(std::chrono::duration<double>(settings_.read_every).count()) {
  if (settings_.replay) {
    std::string why;
    if (auto lines = read_replay(*settings_.replay, &why)) replay_ = std::move(*lines);
    else throw std::runtime_error("device " + name_ + ": " + why);
  }
}

SimDriver::~SimDriver() { *alive_ = false; }

BindResult SimDriver::bind_input(std::string_view channel) {
  for (ChannelId i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == channel) return i;
  Input in;
  in.name = std::string(channel);
  if (auto it = settings_.inputs.find(in.name); it != settings_.inputs.end()) {
    in.generator = it->second;
  } else {
    const bool replayed = std::any_of(replay_.begin(), replay_.end(), [&](const auto& l) { return l.channel == channel; });
    if (!replayed) {
      std::string known;
      for (const auto& [n, g] : settings_.inputs) known += (known.empty() ? "" : ", ") + n;
      return "device " + name_ + " (sim) has no input channel '" + in.name + "'; declare it under channels: " +
             (known.empty() ? "(none declared yet)" : "(declared: " + known + ")");
    }
  }
  input_index_.emplace(in.name, inputs_.size());
  inputs_.push_back(std::move(in));
  return static_cast<ChannelId>(inputs_.size() - 1);
}

BindResult SimDriver::bind_output(std::string_view channel) {
  if (!settings_.outputs.empty() &&
      std::find(settings_.outputs.begin(), settings_.outputs.end(), channel) == settings_.outputs.end()) {
    std::string known;
    for (const auto& n : settings_.outputs) known += (known.empty() ? "" : ", ") + n;
    return "device " + name_ + " (sim) has no output channel '" + std::string(channel) + "'; its outputs: " + known;
  }
  for (ChannelId i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == channel) return i;
  outputs_.push_back({std::string(channel)});
  return static_cast<ChannelId>(outputs_.size() - 1);
}

BindResult SimDriver::bind_text_output(std::string_view channel) {
  if (!settings_.outputs.empty() &&
      std::find(settings_.outputs.begin(), settings_.outputs.end(), channel) == settings_.outputs.end()) {
    std::string known;
    for (const auto& n : settings_.outputs) known += (known.empty() ? "" : ", ") + n;
    return "device " + name_ + " (sim) has no output channel '" + std::string(channel) + "'; its outputs: " + known;
  }
  for (ChannelId i = 0; i < text_outputs_.size(); ++i)
    if (text_outputs_[i].name == channel) return i;
  text_outputs_.push_back({std::string(channel), "", false});
  return static_cast<ChannelId>(text_outputs_.size() - 1);
}

void SimDriver::write_text(ChannelId channel, std::string_view text) {
  if (channel >= text_outputs_.size()) return;
  auto& out = text_outputs_[channel];
  out.text = std::string(text);
  // As write(): a device that is not there keeps the latest text and shows it when back.
  out.pending = state_ != DeviceState::online;
  if (out.pending) return;
  ++counters_.writes_out;
  if (context_.recorder) context_.recorder->record_text(now(), name_, out.name, out.text);
}

std::string SimDriver::last_text(std::string_view channel) const {
  for (const auto& out : text_outputs_)
    if (out.name == channel) return out.text;
  return "";
}

double SimDriver::now() const {
  return std::chrono::duration<double>(drivers::Clock::now() - context_.epoch).count();
}

void SimDriver::start(boost::asio::io_context& loop, drivers::DriverEvents& events) {
  loop_ = &loop;
  events_ = &events;
  timer_ = std::make_unique<boost::asio::steady_timer>(loop);
  batch_.reserve(inputs_.size() * 2);  // a tick emits each input once; a replay line or two more
  state_ = DeviceState::online;
  events_->on_state(state_, "simulated device ready");
  // Replay lines already in the past (a slow start, a reload mid-run) are not replayed in a
  // burst: each channel starts at its latest value, as a real device reports its state.
  const double t = now();
  std::map<std::string, double> latest;
  while (replay_next_ < replay_.size() && replay_[replay_next_].t <= t) {
    latest[replay_[replay_next_].channel] = replay_[replay_next_].value;
    ++replay_next_;
  }
  for (auto& in : inputs_)
    if (auto it = latest.find(in.name); it != latest.end()) emit(in, it->second, t);
  tick();
}

bool SimDriver::in_fault(FaultKind kind, const std::string& channel, double t, const FaultSpec** which) const {
  for (const auto& f : settings_.faults)
    if (f.kind == kind && t >= f.at && t < f.at + f.duration && (f.channel.empty() || f.channel == channel)) {
      if (which) *which = &f;
      return true;
    }
  return false;
}

void SimDriver::update_dropout(double t) {
  const bool down = !settings_.faults.empty() && in_fault(FaultKind::dropout, "", t);  // at every report: cheap without faults
  if (down && state_ == DeviceState::online) {
    state_ = DeviceState::offline;
    ++counters_.reconnects;
    events_->on_state(state_, "fault injection: dropout");
    for (ChannelId i = 0; i < inputs_.size(); ++i) events_->on_stale(i);
  } else if (!down && state_ == DeviceState::offline) {
    come_back(t);
  }
}

void SimDriver::come_back(double t) {
  state_ = DeviceState::online;
  for (auto& in : inputs_) in.sent = false;  // a device that comes back reports its state
  events_->on_state(state_, "back after dropout");
  // The runtime has rewritten what it drives (recorded above, clearing `pending`); what it
  // did not rewrite is the latest value written while away.
  for (auto& out : outputs_)
    if (out.pending) {
      out.pending = false;
      if (context_.recorder) context_.recorder->record(t, name_, out.name, out.value);
    }
  for (auto& out : text_outputs_)
    if (out.pending) {
      out.pending = false;
      if (context_.recorder) context_.recorder->record_text(t, name_, out.name, out.text);
    }
  // Every input reports its state once, changed or not: the value it holds now (a replayed
  // or `generate: none` channel: the latest given while away; a generator: computed by
  // tick()). A `silent` channel reports only what is injected after.
  for (auto& in : inputs_) {
    const bool reports = !in.generator || in.generator->kind == GeneratorKind::none;
    if (reports && in.state) emit(in, *in.state, t);
  }
}

inline void SimDriver::deliver(ChannelId id, double value, double t) {
  ++counters_.samples_in;
  if (batching_) {  // a tick or an injected batch: delivered together at its end
    batch_.push_back({id, value});
    batch_t_ = t;  // converted once, at the batch's end
    return;
  }
  events_->on_sample(id, value, at(t));
}

void SimDriver::deliver_batch() {
  batching_ = false;
  if (!batch_.empty()) events_->on_samples(batch_, at(batch_t_));
  batch_.clear();
}

drivers::Clock::time_point SimDriver::at(double t) const {
  return context_.epoch + std::chrono::duration_cast<drivers::Clock::duration>(std::chrono::duration<double>(t));
}

void SimDriver::emit(Input& in, double value, double t) {
  in.state = value;
  if (state_ != DeviceState::online) return;
  const auto id = static_cast<ChannelId>(&in - inputs_.data());
  if (settings_.faults.empty()) {  // the common case, without the fault bookkeeping
    if (in.sent && value == in.last) return;
    in.last = value;
    in.sent = true;
    deliver(id, value, t);
    return;
  }
  if (const FaultSpec* f = nullptr; in_fault(FaultKind::stuck, in.name, t, &f)) {
    auto [it, fresh] = stuck_at_.emplace(in.name, in.last);
    value = it->second;
  } else {
    stuck_at_.erase(in.name);
  }
  if (const FaultSpec* f = nullptr; in_fault(FaultKind::noise, in.name, t, &f))
    value += f->amount * unit_noise(17, static_cast<unsigned long long>(t * 1000));
  if (in.sent && value == in.last) return;
  in.last = value;
  in.sent = true;
  if (const FaultSpec* f = nullptr; in_fault(FaultKind::latency, in.name, t, &f) && f->amount > 0) {
    auto delayed = std::make_shared<boost::asio::steady_timer>(*loop_, std::chrono::duration_cast<drivers::Clock::duration>(
                                                                            std::chrono::duration<double>(f->amount)));
    delayed->async_wait([this, id, value, delayed, alive = alive_](const boost::system::error_code& ec) {
      if (!ec && *alive && state_ == DeviceState::online) deliver(id, value, now());
    });
    return;
  }
  deliver(id, value, t);
}

void SimDriver::tick() {
  const double t = now();
  ++counters_.reads;
  // read_every_ms, as a paced HID read: the samples the device took since the last wake-up,
  // each its own batch at its own time, then the present. At most as many as hidraw keeps
  // unread (a faster device read this seldom loses the oldest, as a real one does).
  if (pacer_.interval() > 0 && sampled_) {
    int n = 0;
    for (auto d = next_due(last_sample_); d && *d < t && n < kMaxCatchUp; d = next_due(*d), ++n) sample(*d);
  }
  sample(t);
  if (pacer_.interval() > 0) pacer_.drained(t);
  arm();
}

void SimDriver::sample(double t) {
  sampled_ = true;
  last_sample_ = t;
  update_dropout(t);
  batching_ = true;  // one sample, one batch: every channel it changed, with one time stamp
  for (auto& in : inputs_)
    // `generate: none` channels (replayed or injected) report their value on start and after
    // a dropout, otherwise only what is given.
    if (!in.generator || in.generator->kind == GeneratorKind::silent) continue;
    else if (in.generator->kind != GeneratorKind::none) generate_into(in, t);
    else if (!in.sent) emit(in, in.state.value_or(in.last), t);  // start: its state
  while (replay_next_ < replay_.size() && replay_[replay_next_].t <= t) {
    const auto& line = replay_[replay_next_++];
    for (auto& in : inputs_)
      if (in.name == line.channel) emit(in, line.value, t);
  }
  deliver_batch();
}

void SimDriver::generate_into(Input& in, double t) {
  // A quiet channel's emit() would change nothing: the same value, already its state and
  // already reported (a replay line or inject() in between made it report another: then not).
  if (quiet_at(in, t) && in.state == in.quiet_value && (state_ != DeviceState::online || (in.sent && in.last == in.quiet_value)))
    return;
  const GeneratorSpec& g = *in.generator;
  const double v = generate(g, t);
  const double until = settings_.faults.empty() ? quiet_until(g, t) : t;
  in.quiet_from = t;
  in.quiet_until = until;  // until == t: not quiet at any moment
  if (until > t) {
    in.quiet_value = v;
    in.quiet_next = next_change(g, t, settings_.rate_hz).value_or(std::numeric_limits<double>::infinity());
  }
  emit(in, v, t);
}

bool SimDriver::quiet_at(const Input& in, double t) const { return t >= in.quiet_from && t < in.quiet_until; }

std::optional<double> SimDriver::next_due(double t) const {
  // The earliest, as a double (never: infinity): at every report of a 1 kHz device this runs
  // over every channel, most of them quiet.
  constexpr double never = std::numeric_limits<double>::infinity();
  double next = never;
  auto consider = [&](double c) { next = std::min(next, c); };
  for (const auto& in : inputs_) {
    if (!in.generator) continue;
    if (quiet_at(in, t)) consider(in.quiet_next);
    else if (const auto c = next_change(*in.generator, t, settings_.rate_hz)) consider(*c);
  }
  if (replay_next_ < replay_.size()) consider(replay_[replay_next_].t);
  for (const auto& f : settings_.faults) {
    if (f.at > t) consider(f.at);
    if (f.at + f.duration > t) consider(f.at + f.duration);
    // While noise is injected the value changes at the device rate.
    if (f.kind == FaultKind::noise && t >= f.at && t < f.at + f.duration) consider(t + 1.0 / settings_.rate_hz);
  }
  if (next == never) return std::nullopt;
  return next;
}

void SimDriver::arm() {
  if (!timer_) return;
  const auto next = next_due(now());
  if (!next) return;
  // read_every_ms: a change inside the interval after the last wake-up waits for its end.
  const double wake = pacer_.drain_at(*next);
  timer_->expires_at(context_.epoch +
                     std::chrono::duration_cast<drivers::Clock::duration>(std::chrono::duration<double>(wake)));
  timer_->async_wait([this, alive = alive_](const boost::system::error_code& ec) {
    if (!ec && *alive) tick();
  });
}

void SimDriver::write(ChannelId channel, double value) {
  if (channel >= outputs_.size()) return;
  auto& out = outputs_[channel];
  out.value = value;
  // A device that is not there keeps the latest value and shows it when it is back.
  out.pending = state_ != DeviceState::online;
  if (out.pending) return;
  ++counters_.writes_out;
  // now() is a clock read: only when something records (a bench or a panel without --record pays nothing).
  if (context_.recorder && context_.recorder->wants_writes()) context_.recorder->record(now(), name_, out.name, value);
}

void SimDriver::release(ChannelId channel) {
  if (channel >= outputs_.size() || state_ != DeviceState::online) return;
  if (context_.recorder) context_.recorder->record_release(now(), name_, outputs_[channel].name);
}

void SimDriver::stop() {
  if (timer_) timer_->cancel();
  timer_.reset();
  if (context_.recorder) context_.recorder->flush();
  state_ = DeviceState::offline;
}

drivers::ChannelTraits SimDriver::traits(std::string_view channel) const {
  drivers::ChannelTraits t;
  const auto it = settings_.inputs.find(std::string(channel));
  if (it == settings_.inputs.end()) return t;
  switch (it->second.kind) {
    case GeneratorKind::square: t.kind = drivers::ChannelTraits::Kind::binary; break;
    case GeneratorKind::sine:
    case GeneratorKind::ramp:
    case GeneratorKind::noise: t.kind = drivers::ChannelTraits::Kind::analog; break;
    default: break;  // constant, steps, none: as given
  }
  // With no `outputs:` list any name is an output; a declared input is not one.
  t.input_only = std::find(settings_.outputs.begin(), settings_.outputs.end(), channel) == settings_.outputs.end();
  return t;
}

std::vector<drivers::ChannelInfo> SimDriver::channels() const {
  std::vector<drivers::ChannelInfo> out;
  for (const auto& [name, g] : settings_.inputs) out.push_back({name, drivers::Direction::input, "generated"});
  for (const auto& name : settings_.outputs) out.push_back({name, drivers::Direction::output, "recorded"});
  return out;
}

void SimDriver::inject(std::string_view channel, double value) {
  if (auto it = input_index_.find(channel); it != input_index_.end()) emit(inputs_[it->second], value, now());
}

void SimDriver::inject(std::span<const Injection> values) {
  const double t = now();
  batching_ = true;
  for (const auto& [channel, value] : values)
    if (channel < inputs_.size()) emit(inputs_[channel], value, t);
  deliver_batch();
}

std::optional<drivers::ChannelId> SimDriver::input_channel(std::string_view name) const {
  if (auto it = input_index_.find(name); it != input_index_.end()) return static_cast<drivers::ChannelId>(it->second);
  return std::nullopt;
}

void SimDriver::report_stale(std::string_view channel) {
  if (auto it = input_index_.find(channel); it != input_index_.end()) {
    inputs_[it->second].sent = false;  // the next value is reported even if unchanged
    events_->on_stale(static_cast<ChannelId>(it->second));
  }
}

double SimDriver::last_output(std::string_view channel) const {
  for (const auto& out : outputs_)
    if (out.name == channel) return out.value;
  return std::nan("");
}

}  // namespace pb::sim
