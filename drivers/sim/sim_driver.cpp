#include "drivers/sim/sim_driver.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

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
    : name_(std::move(name)), settings_(std::move(settings)), context_(std::move(context)) {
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
  Input in{std::string(channel), std::nullopt, 0, false};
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
    if (outputs_[i] == channel) return i;
  outputs_.emplace_back(channel);
  output_values_.push_back(std::nan(""));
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
    if (text_outputs_[i] == channel) return i;
  text_outputs_.emplace_back(channel);
  texts_.emplace_back();
  return static_cast<ChannelId>(text_outputs_.size() - 1);
}

void SimDriver::write_text(ChannelId channel, std::string_view text) {
  if (channel >= text_outputs_.size()) return;
  if (state_ != DeviceState::online) {
    ++counters_.errors;  // lost, as a write to a device that is not there
    return;
  }
  ++counters_.writes_out;
  texts_[channel] = std::string(text);
  if (context_.recorder) context_.recorder->record_text(now(), name_, text_outputs_[channel], texts_[channel]);
}

std::string SimDriver::last_text(std::string_view channel) const {
  for (std::size_t i = 0; i < text_outputs_.size(); ++i)
    if (text_outputs_[i] == channel) return texts_[i];
  return "";
}

double SimDriver::now() const {
  return std::chrono::duration<double>(drivers::Clock::now() - context_.epoch).count();
}

void SimDriver::start(boost::asio::io_context& loop, drivers::DriverEvents& events) {
  loop_ = &loop;
  events_ = &events;
  timer_ = std::make_unique<boost::asio::steady_timer>(loop);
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
  const bool down = in_fault(FaultKind::dropout, "", t);
  if (down && state_ == DeviceState::online) {
    state_ = DeviceState::offline;
    ++counters_.reconnects;
    events_->on_state(state_, "fault injection: dropout");
    for (ChannelId i = 0; i < inputs_.size(); ++i) events_->on_stale(i);
  } else if (!down && state_ == DeviceState::offline) {
    state_ = DeviceState::online;
    events_->on_state(state_, "back after dropout");
    for (auto& in : inputs_) in.sent = false;  // a device that comes back reports its state
  }
}

void SimDriver::deliver(ChannelId id, double value, drivers::Clock::time_point when) {
  ++counters_.samples_in;
  events_->on_sample(id, value, when);
}

drivers::Clock::time_point SimDriver::at(double t) const {
  return context_.epoch + std::chrono::duration_cast<drivers::Clock::duration>(std::chrono::duration<double>(t));
}

void SimDriver::emit(Input& in, double value, double t) {
  if (state_ != DeviceState::online) return;
  const auto id = static_cast<ChannelId>(&in - inputs_.data());
  if (settings_.faults.empty()) {  // the common case, without the fault bookkeeping
    if (in.sent && value == in.last) return;
    in.last = value;
    in.sent = true;
    deliver(id, value, at(t));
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
      if (!ec && *alive && state_ == DeviceState::online) deliver(id, value, drivers::Clock::now());
    });
    return;
  }
  deliver(id, value, at(t));
}

void SimDriver::tick() {
  const double t = now();
  update_dropout(t);
  for (auto& in : inputs_)
    // `generate: none` channels (replayed or injected) report their value on start and after
    // a dropout, otherwise only what is given.
    if (!in.generator || in.generator->kind == GeneratorKind::silent) continue;
    else if (in.generator->kind != GeneratorKind::none) emit(in, generate(*in.generator, t), t);
    else if (!in.sent) emit(in, in.last, t);  // start, or back after a dropout
  while (replay_next_ < replay_.size() && replay_[replay_next_].t <= t) {
    const auto& line = replay_[replay_next_++];
    for (auto& in : inputs_)
      if (in.name == line.channel) emit(in, line.value, t);
  }
  arm();
}

void SimDriver::arm() {
  if (!timer_) return;
  const double t = now();
  std::optional<double> next;
  auto consider = [&](std::optional<double> c) {
    if (c && (!next || *c < *next)) next = c;
  };
  for (const auto& in : inputs_)
    if (in.generator) consider(next_change(*in.generator, t, settings_.rate_hz));
  if (replay_next_ < replay_.size()) consider(replay_[replay_next_].t);
  for (const auto& f : settings_.faults) {
    if (f.at > t) consider(f.at);
    if (f.at + f.duration > t) consider(f.at + f.duration);
    // While noise is injected the value changes at the device rate.
    if (f.kind == FaultKind::noise && t >= f.at && t < f.at + f.duration) consider(t + 1.0 / settings_.rate_hz);
  }
  if (!next) return;
  timer_->expires_at(context_.epoch +
                     std::chrono::duration_cast<drivers::Clock::duration>(std::chrono::duration<double>(*next)));
  timer_->async_wait([this, alive = alive_](const boost::system::error_code& ec) {
    if (!ec && *alive) tick();
  });
}

void SimDriver::write(ChannelId channel, double value) {
  if (channel >= outputs_.size()) return;
  if (state_ != DeviceState::online) {
    ++counters_.errors;  // a device that is not there loses the write, like real hardware
    return;
  }
  ++counters_.writes_out;
  output_values_[channel] = value;
  if (context_.recorder) context_.recorder->record(now(), name_, outputs_[channel], value);
}

void SimDriver::release(ChannelId channel) {
  if (channel >= outputs_.size() || state_ != DeviceState::online) return;
  if (context_.recorder) context_.recorder->record_release(now(), name_, outputs_[channel]);
}

void SimDriver::stop() {
  if (timer_) timer_->cancel();
  timer_.reset();
  if (context_.recorder) context_.recorder->flush();
  state_ = DeviceState::offline;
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

void SimDriver::report_stale(std::string_view channel) {
  if (auto it = input_index_.find(channel); it != input_index_.end()) {
    inputs_[it->second].sent = false;  // the next value is reported even if unchanged
    events_->on_stale(static_cast<ChannelId>(it->second));
  }
}

double SimDriver::last_output(std::string_view channel) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i] == channel) return output_values_[i];
  return std::nan("");
}

}  // namespace pb::sim
