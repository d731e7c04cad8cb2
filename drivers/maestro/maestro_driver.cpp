#include "drivers/maestro/maestro_driver.hpp"

#include <algorithm>
#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <charconv>
#include <optional>

#include "drivers/maestro/protocol.hpp"
#include "drivers/maestro/serial_link.hpp"
#include "drivers/maestro/usb_link.hpp"
#include "drivers/common/device_lifecycle.hpp"
#include "drivers/common/pimpl_driver_calls.hpp"
#include "core/diag/plural.hpp"

namespace pb::maestro {

namespace asio = boost::asio;
using drivers::ChannelId;
using drivers::Clock;
using drivers::DeviceState;

namespace {

std::optional<unsigned> index_after(std::string_view channel, std::string_view prefix) {
  if (!channel.starts_with(prefix)) return std::nullopt;
  channel.remove_prefix(prefix.size());
  unsigned n = 0;
  auto [end, ec] = std::from_chars(channel.data(), channel.data() + channel.size(), n);
  if (ec != std::errc() || end != channel.data() + channel.size() || channel.empty()) return std::nullopt;
  return n;
}

// Quarter microseconds as microseconds ("1500", "1500.25").
std::string format_us(std::uint16_t quarter_us) {
  std::string s = std::to_string(quarter_us / 4);
  if (const unsigned frac = quarter_us % 4; frac != 0) s += frac == 2 ? ".5" : (frac == 1 ? ".25" : ".75");
  return s;
}

}  // namespace

std::unique_ptr<Link> make_link(asio::io_context& loop, const MaestroSettings& s) {
  if (s.port) return std::make_unique<SerialLink>(loop, *s.port, Framing{s.device_number});
  return std::make_unique<UsbLink>(s.model, s.serial);
}

struct MaestroDriverImpl : std::enable_shared_from_this<MaestroDriverImpl> {
  enum class Kind : std::uint8_t { servo, position, errors };
  struct Binding {
    Kind kind;
    unsigned channel = 0;
    std::optional<double> last;  // input: last delivered
  };

  std::string name;
  MaestroSettings settings;
  LinkFactory factory;
  std::vector<Binding> bindings;
  std::array<std::optional<std::uint16_t>, kMaxChannels> targets{};  // latest written, per channel
  std::array<bool, kMaxChannels> dirty{};
  // What the Maestro was last sent per channel (0: off), and whether a poll has read a
  // position other than 0 there since it was last off (the Maestro took it). A channel it
  // took that reads 0 again lost its target without being told: the Maestro restarted or went
  // to its on-error state.
  std::array<std::optional<std::uint16_t>, kMaxChannels> sent{};
  std::array<bool, kMaxChannels> taken{};
  bool flush_posted = false;

  asio::io_context* loop = nullptr;
  drivers::DriverEvents* events = nullptr;
  std::unique_ptr<Link> link;
  std::optional<asio::steady_timer> poll_timer;
  bool querying = false;
  bool stopped = false;
  std::string opened_what;
  drivers::DeviceLifecycle life;
  drivers::Counters counts;

  MaestroDriverImpl(std::string n, MaestroSettings s, LinkFactory f)
      : name(std::move(n)), settings(std::move(s)), factory(std::move(f)), life(prefix(), settings.reconnect) {
    if (!factory) factory = make_link;
  }

  std::string prefix() const { return "device '" + name + "' (maestro)"; }

  drivers::BindResult bind(std::string_view channel, bool input) {
    const unsigned limit = settings.channel_limit();
    Binding b{Kind::servo, 0, std::nullopt};
    std::optional<unsigned> n;
    if (input && channel == "errors") b.kind = Kind::errors;
    else if (input && (n = index_after(channel, "position.")) && *n < limit) b = {Kind::position, *n, std::nullopt};
    else if (!input && (n = index_after(channel, "servo.")) && *n < limit) b = {Kind::servo, *n, std::nullopt};
    else {
      const std::string last = std::to_string(limit - 1);
      return prefix() + " has no " + (input ? "input" : "output") + " channel '" + std::string(channel) + "'; " +
             (input ? "inputs: position.0 .. position." + last + ", errors" : "outputs: servo.0 .. servo." + last) +
             (settings.model ? std::string(" (") + settings.model->product + ")" : std::string());
    }
    for (std::size_t i = 0; i < bindings.size(); ++i)
      if (bindings[i].kind == b.kind && bindings[i].channel == b.channel) return static_cast<ChannelId>(i);
    bindings.push_back(b);
    return static_cast<ChannelId>(bindings.size() - 1);
  }

  void set_state(DeviceState s, const std::string& reason) { life.set_state(s, reason); }

  // The position inputs, then every channel that was sent a pulse (read to see that the
  // Maestro still has it; a channel read for both is asked once).
  std::vector<std::uint8_t> polled_channels() const {
    std::vector<std::uint8_t> out;
    for (const auto& b : bindings)
      if (b.kind == Kind::position) out.push_back(static_cast<std::uint8_t>(b.channel));
    for (unsigned c = 0; c < kMaxChannels; ++c)
      if (sent[c].value_or(0) != 0 && std::find(out.begin(), out.end(), c) == out.end())
        out.push_back(static_cast<std::uint8_t>(c));
    return out;
  }

  // The channels' speeds and accelerations, then every target known (the latest only, as one
  // change set): what a Maestro is told when it is opened, and again when it forgot.
  std::vector<Command> whole_state() {
    std::vector<Command> cmds;
    for (const auto& [ch, c] : settings.channels) {
      if (c.speed) cmds.push_back({Command::Kind::speed, static_cast<std::uint8_t>(ch), *c.speed, {}});
      if (c.acceleration)
        cmds.push_back({Command::Kind::acceleration, static_cast<std::uint8_t>(ch), *c.acceleration, {}});
    }
    for (unsigned ch = 0; ch < kMaxChannels; ++ch) dirty[ch] = targets[ch].has_value();
    for (auto& c : change_set()) cmds.push_back(std::move(c));
    dirty.fill(false);
    return cmds;
  }

  void open() {
    if (stopped) return;
    if (!link) {
      link = factory(*loop, settings);
      link->on_lost = [w = weak_from_this()](const std::string& why) {
        // Posted: the link reports from inside send()/query(); handle it once the call is done.
        if (auto self = w.lock()) asio::post(*self->loop, [w, why] {
            if (auto s = w.lock()) s->lost(why);
          });
      };
    }
    std::string what;
    if (!link->open(what)) {
      set_state(DeviceState::offline, what);
      return schedule_retry();
    }
    unsigned highest = 0;
    for (const auto& b : bindings)
      if (b.kind != Kind::errors) highest = std::max(highest, b.channel + 1);
    for (const auto& [ch, c] : settings.channels) highest = std::max(highest, ch + 1);
    if (highest > link->channel_count()) {
      link->close();
      set_state(DeviceState::offline, what + " has " + count_of(link->channel_count(), "channel") + ", but channel " +
                                          std::to_string(highest - 1) + " is used (set `model:` to the one you have)");
      return schedule_retry();
    }
    if (life.opened()) ++counts.reconnects;
    opened_what = what;
    querying = false;
    taken.fill(false);  // a reopened Maestro may be another one, or a restarted one
    const auto start = whole_state();
    for (auto& b : bindings) b.last.reset();  // deliver every input afresh after a (re)open
    set_state(DeviceState::online, "open: " + what);
    send(start);
    if (link->is_open()) arm_poll(std::chrono::milliseconds(0));
  }

  void send(const std::vector<Command>& cmds) {
    if (cmds.empty() || !link || !link->is_open()) return;
    counts.writes_out += cmds.size();
    for (const auto& c : cmds) {
      if (c.kind == Command::Kind::target) note_sent(c.channel, c.value);
      if (c.kind == Command::Kind::targets)
        for (std::size_t k = 0; k < c.targets.size(); ++k) note_sent(static_cast<unsigned>(c.channel + k), c.targets[k]);
    }
    link->send(cmds);
  }

  // From off, a channel counts as taken only once a poll reads it; from one pulse to another
  // it stays taken (the Maestro moves from the one toward the other, never through 0).
  void note_sent(unsigned c, std::uint16_t q) {
    if (c >= kMaxChannels) return;
    if (q == 0) taken[c] = false;
    sent[c] = q;
  }

  void schedule_retry() {
    life.retry_later(weak_from_this(), &MaestroDriverImpl::open);
  }

  void lost(const std::string& why) {
    if (stopped || !link) return;
    ++counts.errors;
    link->close();
    poll_timer->cancel();
    querying = false;
    set_state(DeviceState::offline, why);
    schedule_retry();
  }

  void arm_poll(Clock::duration after) {
    poll_timer->expires_after(after);
    poll_timer->async_wait([w = weak_from_this()](const boost::system::error_code& ec) {
      if (auto self = w.lock(); self && !ec) self->poll();
    });
  }

  void poll() {
    if (stopped || !link || !link->is_open()) return;
    arm_poll(settings.poll);
    if (querying) return;
    querying = true;
    const auto channels = polled_channels();
    link->query(channels, [w = weak_from_this(), channels](std::optional<PollResult> r, const std::string& problem) {
      if (auto self = w.lock()) self->answered(channels, r, problem);
    });
  }

  void answered(const std::vector<std::uint8_t>& channels, const std::optional<PollResult>& r, const std::string& problem) {
    querying = false;
    if (stopped) return;
    if (!r) {
      ++counts.errors;
      return set_state(DeviceState::degraded, problem);
    }
    ++counts.samples_in;
    const auto now = Clock::now();
    for (std::size_t i = 0; i < bindings.size(); ++i) {
      auto& b = bindings[i];
      std::optional<double> v;
      if (b.kind == Kind::errors) v = r->errors;
      else if (b.kind == Kind::position) {
        auto it = std::find(channels.begin(), channels.end(), b.channel);
        if (it != channels.end() && static_cast<std::size_t>(it - channels.begin()) < r->positions.size())
          v = r->positions[static_cast<std::size_t>(it - channels.begin())] / 4.0;
      }
      if (!v || b.last == v) continue;
      b.last = v;
      if (events) events->on_sample(static_cast<ChannelId>(i), *v, now);
    }
    if (const auto forgot = forgotten(channels, r->positions)) restore(*forgot);
    if (r->errors) set_state(DeviceState::degraded, "errors: " + describe_errors(r->errors));
    else set_state(DeviceState::online, "open: " + opened_what);
  }

  // The first channel the Maestro had taken and now reads 0 (no pulses) though it was sent a
  // pulse; each other channel read notes whether it was taken. Commands sent after the query
  // are behind it on the line, so what it read was the state after everything sent before.
  std::optional<unsigned> forgotten(const std::vector<std::uint8_t>& channels, const std::vector<std::uint16_t>& pos) {
    std::optional<unsigned> first;
    for (std::size_t k = 0; k < channels.size() && k < pos.size(); ++k) {
      const unsigned c = channels[k];
      if (sent[c].value_or(0) == 0) continue;
      if (pos[k] != 0) taken[c] = true;
      else if (taken[c] && !first) first = c;
    }
    return first;
  }

  // Without this, a Maestro that restarts while its port stays open (a brownout on a shared
  // servo supply, with a TTL serial link) would leave every needle limp or at its home
  // position until its value next changes, which for a steady gauge is never.
  void restore(unsigned channel) {
    ++counts.errors;
    taken.fill(false);
    if (events)
      events->on_fault(prefix() + ": servo." + std::to_string(channel) + " reads no pulses though it was sent " +
                       format_us(*sent[channel]) + " us: the Maestro restarted (is its logic power dropping when the "
                       "servos draw current?) or went to its on-error state; sending its speeds, accelerations and "
                       "every target again");
    send(whole_state());
  }

  void set_target(ChannelId ch, std::uint16_t q) {
    const unsigned c = bindings[ch].channel;
    if (targets[c] == q && !dirty[c]) return;
    targets[c] = q;
    dirty[c] = true;
  }

  // A release is not followed by the daemon's flush(): the driver posts one.
  void post_flush() {
    if (!loop || flush_posted) return;  // before start: sent on open
    flush_posted = true;
    asio::post(*loop, [w = weak_from_this()] {
      if (auto self = w.lock()) self->flush();
    });
  }

  // Set Multiple Targets exists on the Mini Maestros' serial command port only.
  bool multi_target() const { return settings.port && settings.model && settings.model->channels > 6; }

  // The change set as commands: with Set Multiple Targets, each run of consecutive channels
  // whose targets are known becomes one command (a channel in the run that did not change is
  // sent its target again, which leaves it as it is), trimmed to start and end on a changed one;
  // otherwise one Set Target per changed channel, all in one write().
  std::vector<Command> change_set() {
    std::vector<Command> cmds;
    for (unsigned c = 0; c < kMaxChannels; ++c) {
      if (!dirty[c] || !targets[c]) continue;
      if (!multi_target()) {
        cmds.push_back({Command::Kind::target, static_cast<std::uint8_t>(c), *targets[c], {}});
        continue;
      }
      unsigned last = c;  // the last changed channel of the run starting at c
      for (unsigned k = c + 1; k < kMaxChannels && targets[k]; ++k)
        if (dirty[k]) last = k;
      if (last == c) {
        cmds.push_back({Command::Kind::target, static_cast<std::uint8_t>(c), *targets[c], {}});
        continue;
      }
      Command m{Command::Kind::targets, static_cast<std::uint8_t>(c), 0, {}};
      for (unsigned k = c; k <= last; ++k) {
        m.targets.push_back(*targets[k]);
        dirty[k] = false;
      }
      cmds.push_back(std::move(m));
      c = last;
    }
    return cmds;
  }

  void flush() {
    flush_posted = false;
    if (!link || !link->is_open()) return;  // offline: every target is sent on open
    auto cmds = change_set();
    dirty.fill(false);
    send(cmds);
  }

  void write(ChannelId ch, double us) {
    if (ch >= bindings.size() || bindings[ch].kind != Kind::servo) return;
    auto q = target_from_us(us);
    if (!q) {
      ++counts.dropped;  // NaN or outside 0..4095.75 us: not a pulse width the Maestro can make
      return;
    }
    set_target(ch, *q);
  }

  void stop() {
    if (stopped) return;
    if (link && link->is_open()) flush();  // the park values the daemon just wrote
    stopped = true;
    life.stop();
    if (poll_timer) poll_timer->cancel();
    if (link) link->close();
    set_state(DeviceState::offline, "stopped");
  }

  // The contract's calls (PimplDriver forwards them here).
  drivers::BindResult bind_input(std::string_view channel) { return bind(channel, true); }
  drivers::BindResult bind_output(std::string_view channel) { return bind(channel, false); }

  // Joined the loop (PimplDriver::start): the timers on it, then the first open.
  void start() {
    poll_timer.emplace(*loop);
    open();
  }

  // Target 0 is the Maestro's "off": no more pulses on that channel (a servo goes limp where it is).
  void release(ChannelId channel) {
    if (channel >= bindings.size() || bindings[channel].kind != Kind::servo) return;
    set_target(channel, 0);
    post_flush();
  }

  DeviceState state() const { return life.state(); }

  drivers::Counters counters() const {
    auto c = counts;
    if (link) c.dropped += link->dropped();
    return c;
  }

  drivers::ChannelTraits traits(std::string_view channel) const {
    drivers::ChannelTraits t;
    if (channel.starts_with("servo.")) {
      t.min = 0;
      t.max = 4095.75;  // 14 bits of quarter microseconds
      t.range_note = "a Maestro target is 0 to 4095.75 us (quarter microseconds on the wire)";
    } else if (channel.starts_with("position.")) {
      t.kind = drivers::ChannelTraits::Kind::analog;
    }
    return t;
  }

  std::vector<drivers::ChannelInfo> channels() const {
    std::vector<drivers::ChannelInfo> out;
    const unsigned n = settings.channel_limit();
    for (unsigned c = 0; c < n; ++c)
      out.push_back({"servo." + std::to_string(c), drivers::Direction::output, "pulse width us, 0..4095.75 (0 = off)"});
    for (unsigned c = 0; c < n; ++c)
      out.push_back({"position." + std::to_string(c), drivers::Direction::input, "reported position, us"});
    out.push_back({"errors", drivers::Direction::input, "error register bits (serial_signal .. script_program_counter)"});
    return out;
  }
};

MaestroDriver::MaestroDriver(std::string name, MaestroSettings settings, LinkFactory factory)
    : PimplDriver(std::make_shared<MaestroDriverImpl>(std::move(name), std::move(settings), std::move(factory))) {}

std::unique_ptr<drivers::Driver> make_maestro_driver(std::string name, const MaestroSettings& settings) {
  return std::make_unique<MaestroDriver>(std::move(name), settings);
}

}  // namespace pb::maestro

template class pb::drivers::PimplDriver<pb::maestro::MaestroDriverImpl>;
