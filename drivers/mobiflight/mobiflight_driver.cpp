#include "drivers/mobiflight/mobiflight_driver.hpp"

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cmath>
#include <filesystem>
#include <map>

#include "drivers/mobiflight/board_channels.hpp"
#include "drivers/mobiflight/board_session.hpp"
#include "drivers/mobiflight/output_commands.hpp"
#include "drivers/mobiflight/session_pool.hpp"
#include "drivers/common/device_lifecycle.hpp"
#include "drivers/common/pimpl_driver_calls.hpp"

namespace pb::mobiflight {

namespace asio = boost::asio;
using drivers::ChannelId;
using drivers::Clock;
using drivers::DeviceState;

struct MobiFlightDriverImpl : BoardSession::Listener, std::enable_shared_from_this<MobiFlightDriverImpl> {
  struct In {
    ChannelSpec spec;
    double last = 0;
    bool sent = false;
  };

  std::string name;
  MobiFlightSettings settings;
  std::shared_ptr<drivers::DriverMemory> memory;
  std::vector<In> ins;
  std::map<std::string, std::vector<std::size_t>, std::less<>> ins_by_device;  // "button.Btn1" -> ins
  OutputCommands outputs;
  std::map<std::string, long> encoder_counts;
  bool flush_posted = false;
  std::string out_bytes;

  asio::io_context* loop = nullptr;
  drivers::DriverEvents* events = nullptr;
  std::unique_ptr<BoardSession> session;
  // match: the by-id ports still to try in this round, and what the tried ones were.
  std::vector<std::string> candidates;
  std::vector<std::string> tried;
  bool stopped = false;
  bool ever_ready = false;
  drivers::DeviceLifecycle life;
  std::string problems;  // bound channels the board does not have
  std::string ready_reason;  // what on_ready() said: the board, its port, the problems
  drivers::Counters counts;

  MobiFlightDriverImpl(std::string n, MobiFlightSettings s, std::shared_ptr<drivers::DriverMemory> m)
      : name(std::move(n)), settings(std::move(s)), memory(std::move(m)), life(prefix(), settings.reconnect) {}

  std::string prefix() const { return "device '" + name + "' (mobiflight)"; }
  SessionTiming timing() const { return {settings.boot_wait, settings.reply_timeout, settings.keepalive}; }

  void set_state(DeviceState s, const std::string& reason) { life.set_state(s, reason); }

  drivers::BindResult bind(std::string_view channel, Binding as) {
    std::string why;
    auto spec = parse_channel(channel, as, &why);
    if (!spec) return prefix() + " has no " + (as == Binding::input ? "input" : as == Binding::output ? "output" : "text") +
                      " channel '" + std::string(channel) + "': " + why;
    if (settings.board && !check_channel(*spec, *settings.board, &why))
      return prefix() + ": channel '" + std::string(channel) + "': " + why;
    if (as != Binding::input) return outputs.bind(*spec);
    for (std::size_t i = 0; i < ins.size(); ++i)
      if (ins[i].spec == *spec) return static_cast<ChannelId>(i);
    ins.push_back({*spec, 0, false});
    ins_by_device[std::string(to_string(spec->kind)) + "." + spec->name].push_back(ins.size() - 1);
    return static_cast<ChannelId>(ins.size() - 1);
  }

  // ---- connecting ----
  void connect() {
    if (stopped) return;
    if (settings.match_serial) return find_by_serial();
    if (auto kept = SessionPool::of(*loop).claim_port(*settings.port); kept && kept->is_open()) return adopt(std::move(kept));
    session = std::make_unique<BoardSession>(*loop, *settings.port, timing());
    session->set_plan(settings.board);
    session->set_listener(this);
    std::string why;
    if (!session->open(&why)) {
      session.reset();
      set_state(DeviceState::offline, why);
      return schedule_retry();
    }
    set_state(DeviceState::offline, "port " + *settings.port + " open, waiting for the board");
  }

  // A session another driver (the one before a reload, or a `match:` search) left open.
  void adopt(std::unique_ptr<BoardSession> kept) {
    session = std::move(kept);
    session->set_plan(settings.board);
    session->set_listener(this);
    set_state(DeviceState::offline, "port " + session->port() + " kept open, checking the board");
    session->resume();
  }

  void find_by_serial() {
    if (auto kept = SessionPool::of(*loop).claim_serial(*settings.match_serial); kept && kept->is_open())
      return adopt(std::move(kept));
    candidates.clear();
    tried.clear();
    std::error_code ec;
    for (std::filesystem::directory_iterator it(settings.by_id_dir, ec), end; !ec && it != end; it.increment(ec))
      candidates.push_back(it->path().string());
    std::sort(candidates.begin(), candidates.end(), std::greater<>());  // popped from the back: in name order
    try_next_candidate();
  }

  void try_next_candidate() {
    if (stopped) return;
    while (!candidates.empty()) {
      const std::string port = candidates.back();
      candidates.pop_back();
      if (SessionPool::of(*loop).parked(port)) {
        tried.push_back(port + " (kept for another device)");
        continue;
      }
      session = std::make_unique<BoardSession>(*loop, port, timing());
      session->set_plan(settings.board);
      session->set_listener(this);
      std::string why;
      if (session->open(&why)) {
        set_state(DeviceState::offline, "looking for serial " + *settings.match_serial + ": asking " + port);
        return;
      }
      session.reset();
      tried.push_back(why);
    }
    std::string list;
    for (const auto& t : tried) list += (list.empty() ? "" : "; ") + t;
    set_state(DeviceState::offline, "no board with serial " + *settings.match_serial + " in " + settings.by_id_dir +
                                        (list.empty() ? " (no ports there)" : " (" + list + ")"));
    schedule_retry();
  }

  void schedule_retry() {
    life.retry_later(weak_from_this(), &MobiFlightDriverImpl::connect);
  }

  // ---- BoardSession::Listener ----
  bool on_identified(const BoardInfo& info) override {
    if (!settings.match_serial || info.serial == *settings.match_serial) return true;
    // Another board: leave it open for the device of this panel that wants it, try the next.
    tried.push_back(session->port() + " is " + info.serial);
    asio::post(*loop, [w = weak_from_this()] {
      auto self = w.lock();
      if (!self || !self->session) return;
      self->session->set_listener(nullptr);
      SessionPool::of(*self->loop).park(std::move(self->session), std::chrono::seconds(10));
      self->try_next_candidate();
    });
    return false;
  }

  void on_input(const Event& e) override {
    const auto now = Clock::now();
    ++counts.samples_in;
    if (auto* b = std::get_if<ButtonEvent>(&e)) return deliver("button." + b->name, b->pressed ? 1.0 : 0.0, now);
    if (auto* a = std::get_if<AnalogEvent>(&e)) return deliver("analog." + a->name, a->value, now);
    if (auto* s = std::get_if<InputShifterEvent>(&e)) return deliver_pin("inputshifter." + s->name, s->pin, s->pressed, now);
    if (auto* m = std::get_if<DigInMuxEvent>(&e)) return deliver_pin("diginmux." + m->name, m->channel, m->pressed, now);
    if (auto* en = std::get_if<EncoderEvent>(&e)) return turned(*en, now);
  }

  void send_to(std::size_t i, double v, Clock::time_point t, bool always = false) {
    auto& in = ins[i];
    if (in.sent && in.last == v && !always) return;
    in.last = v;
    in.sent = true;
    if (events) events->on_sample(static_cast<ChannelId>(i), v, t);
  }

  void deliver(std::string_view device, double v, Clock::time_point t) {
    auto it = ins_by_device.find(device);
    if (it == ins_by_device.end()) return;
    for (auto i : it->second)
      if (ins[i].spec.role == Role::value) send_to(i, v, t);
  }

  void deliver_pin(std::string_view device, int pin, bool pressed, Clock::time_point t) {
    auto it = ins_by_device.find(device);
    if (it == ins_by_device.end()) return;
    for (auto i : it->second)
      if (ins[i].spec.sub == pin) send_to(i, pressed ? 1.0 : 0.0, t);
  }

  std::string memory_key(const std::string& encoder) const { return name + "/encoder." + encoder; }

  void turned(const EncoderEvent& e, Clock::time_point t) {
    long& count = encoder_counts[e.name];
    count += e.detents;
    if (memory) memory->put(memory_key(e.name), static_cast<double>(count));
    auto it = ins_by_device.find("encoder." + e.name);
    if (it == ins_by_device.end()) return;
    for (auto i : it->second) {
      const Role r = ins[i].spec.role;
      if (r == Role::value) send_to(i, static_cast<double>(count), t);
      else if ((r == Role::up && e.detents > 0) || (r == Role::down && e.detents < 0)) {
        send_to(i, 1.0, t, true);  // one press per detent
        send_to(i, 0.0, t, true);
      }
    }
  }

  void on_ready(bool uploaded) override {
    ever_ready = true;
    life.opened();  // the backoff starts again; sessions lost are counted as they end (on_down)
    const auto& info = *session->info();
    const auto& config = *session->config();
    problems = outputs.place_all(config, settings.board);
    for (const auto& in : ins) {
      std::string why;
      if (!place(in.spec, config, settings.board, &why)) problems += (problems.empty() ? "" : "; ") + why;
    }
    // Inputs the trigger does not report: encoders count on from where they were.
    const auto now = Clock::now();
    for (std::size_t i = 0; i < ins.size(); ++i) {
      const auto& s = ins[i].spec;
      if (s.kind != DeviceKind::encoder) continue;
      if (s.role == Role::value) {
        long& count = encoder_counts[s.name];
        if (memory && count == 0)
          if (auto v = memory->get(memory_key(s.name))) count = static_cast<long>(*v);
        send_to(i, static_cast<double>(count), now, true);
      } else {
        send_to(i, 0.0, now, true);
      }
    }
    outputs.mark_all_dirty(settings.board);  // the board may have lost them (a reset, a replug)
    flush();
    const std::string what = "board " + info.serial + " (" + info.type + " '" + info.name + "', firmware " + info.firmware +
                             ") on " + session->port() + (uploaded ? ", config uploaded" : ", config as it was");
    ready_reason = problems.empty() ? what : what + "; " + problems;
    set_state(problems.empty() ? DeviceState::online : DeviceState::degraded, ready_reason);
  }

  void on_reset(const std::string& why) override {
    ++counts.reconnects;
    for (auto& in : ins) in.sent = false;  // the board reports every state afresh
    set_state(DeviceState::offline, why + "; reading it again");
  }

  void on_down(const std::string& why) override {
    ++counts.errors;
    if (settings.match_serial && !ever_ready) tried.push_back(why);
    if (ever_ready) ++counts.reconnects;
    for (auto& in : ins) in.sent = false;
    set_state(DeviceState::offline, why);
    // Destroyed after this call returns (we are inside one of its handlers).
    asio::post(*loop, [w = weak_from_this()] {
      auto self = w.lock();
      if (!self || self->stopped) return;
      self->session.reset();
      if (self->settings.match_serial && !self->candidates.empty()) return self->try_next_candidate();
      self->schedule_retry();
    });
  }

  void on_trouble(const std::string& why) override { set_state(DeviceState::offline, why); }

  void on_drained() override { flush(); }

  void on_status(const std::string& text) override {
    if (life.state() == DeviceState::offline) return;
    set_state(DeviceState::degraded, ready_reason + "; " + text);
  }

  // ---- writing ----
  void request_flush() {
    if (!loop || flush_posted) return;
    flush_posted = true;
    asio::post(*loop, [w = weak_from_this()] {
      if (auto self = w.lock()) self->flush();
    });
  }

  // `at_stop`: the park values go even into a full port (close() gives them time to leave).
  void flush(bool at_stop = false) {
    flush_posted = false;
    if (!session || session->phase() != BoardSession::Phase::ready) return;  // sent on ready
    // The port is full (a board busy, a slow USB-serial chip): the values stay in `outputs`,
    // the latest per output only, and go when it has room (on_drained). Queuing them here
    // instead would deliver every old value, late.
    if (session->queued() > 0 && !at_stop) return;
    out_bytes.clear();  // reused: the hot path allocates nothing once warm
    counts.writes_out += outputs.take_commands(out_bytes);
    if (!out_bytes.empty()) session->send(out_bytes);
  }

  void write(ChannelId ch, double v) {
    if (!outputs.set(ch, v)) {
      ++counts.dropped;
      return;
    }
    request_flush();
  }

  void write_text(ChannelId ch, std::string_view text) {
    if (!outputs.set_text(ch, text)) return;
    request_flush();
  }

  void stop(bool keep_open) {
    if (stopped) return;
    flush(true);  // the park values the daemon just wrote
    stopped = true;
    life.stop();
    if (session) {
      if (keep_open && session->is_open()) {
        session->set_listener(nullptr);
        SessionPool::of(*loop).park(std::move(session));
      } else {
        session->close();
      }
      session.reset();
    }
    set_state(DeviceState::offline, keep_open ? "handed over (port kept open)" : "stopped");
  }

  // The contract's calls (PimplDriver forwards them here).
  drivers::BindResult bind_input(std::string_view channel) { return bind(channel, Binding::input); }
  drivers::BindResult bind_output(std::string_view channel) { return bind(channel, Binding::output); }

  drivers::BindResult bind_text_output(std::string_view channel) {
    return bind(channel, Binding::text);
  }

  // Joined the loop (PimplDriver::start): the first connect.
  void start() {
    connect();
  }

  void stop() { stop(false); }
  void hand_over() { stop(true); }
  DeviceState state() const { return life.state(); }

  drivers::Counters counters() const {
    auto c = counts;
    if (session) c.dropped += session->dropped();
    return c;
  }

  std::vector<drivers::ChannelInfo> channels() const {
    std::optional<BoardConfig> config;
    if (session && session->config()) config = *session->config();
    else if (settings.board) {
      config.emplace();
      for (const auto& e : *settings.board) {
        BoardDevice d;
        d.type = e.type;
        d.name = e.name;
        for (const auto& f : e.fields) d.fields.push_back(std::to_string(f.number));
        config->devices.push_back(std::move(d));
      }
    }
    std::vector<drivers::ChannelInfo> out;
    if (config)
      for (const auto& c : offered_channels(*config))
        out.push_back({c.name, c.input ? drivers::Direction::input : drivers::Direction::output, c.detail});
    return out;
  }
};

MobiFlightDriver::MobiFlightDriver(std::string name, MobiFlightSettings settings, std::shared_ptr<drivers::DriverMemory> memory)
    : PimplDriver(std::make_shared<MobiFlightDriverImpl>(std::move(name), std::move(settings), std::move(memory))) {}

std::string MobiFlightDriver::board_summary() const {
  if (!impl_->session || !impl_->session->info()) return "";
  const auto& i = *impl_->session->info();
  std::string s = i.type + " '" + i.name + "' serial " + i.serial + ", firmware " + i.firmware + " on " + impl_->session->port();
  if (impl_->session->config()) s += "; holds: " + impl_->session->config()->summary();
  return s;
}

std::unique_ptr<drivers::Driver> make_mobiflight_driver(std::string name, const MobiFlightSettings& settings,
                                                        std::shared_ptr<drivers::DriverMemory> memory) {
  return std::make_unique<MobiFlightDriver>(std::move(name), settings, std::move(memory));
}

}  // namespace pb::mobiflight

template class pb::drivers::PimplDriver<pb::mobiflight::MobiFlightDriverImpl>;
