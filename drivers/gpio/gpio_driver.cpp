#include "drivers/gpio/gpio_driver.hpp"

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <optional>

#include "drivers/gpio/debouncer.hpp"
#include "drivers/gpio/event_clock.hpp"
#include "drivers/gpio/gpio_channels.hpp"
#include "drivers/gpio/gpio_chip_native.hpp"
#include "drivers/gpio/matrix_scan.hpp"
#include "drivers/common/device_lifecycle.hpp"
#include "drivers/common/pimpl_driver_calls.hpp"

namespace pb::gpio {

namespace asio = boost::asio;
using drivers::ChannelId;
using drivers::Clock;
using drivers::DeviceState;

namespace {

constexpr auto kPresenceCheck = std::chrono::milliseconds(500);
constexpr int kMaxReadsPerWakeup = 64;  // x 16 events: other handlers get their turn

std::bitset<32> flags_of(Bias b, bool active_low) {
  std::bitset<32> f;
  if (active_low) f |= gpiod::line_request::FLAG_ACTIVE_LOW;
  if (b == Bias::disable) f |= gpiod::line_request::FLAG_BIAS_DISABLE;
  if (b == Bias::pull_up) f |= gpiod::line_request::FLAG_BIAS_PULL_UP;
  if (b == Bias::pull_down) f |= gpiod::line_request::FLAG_BIAS_PULL_DOWN;
  return f;
}

}  // namespace

struct GpioDriverImpl : std::enable_shared_from_this<GpioDriverImpl> {
  struct Input {
    gpiod::line line;  // requested for both edges while open
    std::optional<asio::posix::stream_descriptor> stream;
    Debouncer debouncer;
  };
  struct Matrix {
    OutputLines rows;
    gpiod::line_bulk columns;
    MatrixScan scan;
    std::optional<asio::steady_timer> timer;
    Clock::duration tick{};
    Clock::time_point next_tick{};
  };

  std::string name;
  GpioSettings settings;
  GpioChannels table;
  std::shared_ptr<drivers::DriverMemory> memory;
  std::vector<bool> bound;

  std::string memory_key(std::size_t output) const { return name + "/" + settings.outputs[output].channel; }

  asio::io_context* loop = nullptr;
  drivers::DriverEvents* events = nullptr;
  // Member order matters for destruction: streams (in inputs) let go of the fds before the
  // lines and the chip that own them go.
  GpioChip chip;
  OutputLines outputs;
  std::vector<std::optional<bool>> output_values;  // latest written, re-driven on reopen
  bool outputs_dirty = false;                      // written since the last flush()
  std::vector<Input> inputs;
  std::vector<Matrix> matrices;
  std::optional<asio::steady_timer> debounce_timer, presence_timer;
  std::uint64_t generation = 0;  // bumped on every close: handlers of an older open do nothing
  bool open_now = false;
  bool stopped = false;
  drivers::DeviceLifecycle life{"device '" + name + "'", settings.reconnect};
  drivers::Counters counts;

  GpioDriverImpl(std::string n, GpioSettings s, std::shared_ptr<drivers::DriverMemory> m)
      : name(std::move(n)), settings(std::move(s)), table(name, settings), memory(std::move(m)) {
    bound.assign(table.all().size(), false);
    output_values.assign(settings.outputs.size(), std::nullopt);
    // What the previous panel left on the lines (a reload): kept until this one writes.
    if (memory)
      for (std::size_t o = 0; o < settings.outputs.size(); ++o)
        if (auto v = memory->get(memory_key(o))) output_values[o] = *v >= 0.5;
    for (const auto& in : settings.inputs) inputs.push_back({{}, std::nullopt, Debouncer(in.debounce)});
    for (const auto& m : settings.matrices) {
      Matrix mx{{}, {}, MatrixScan(m.rows.size(), m.columns.size(), m.debounce), std::nullopt, {}, {}};
      mx.tick = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / (m.scan_hz * m.rows.size())));
      matrices.push_back(std::move(mx));
    }
  }

  drivers::BindResult bind(std::string_view channel, drivers::Direction d) {
    auto r = table.bind(channel, d);
    if (auto* id = std::get_if<ChannelId>(&r)) bound[*id] = true;
    return r;
  }

  void set_state(DeviceState s, const std::string& reason) { life.set_state(s, reason); }

  void sample(ChannelId ch, bool level, Clock::time_point t) {
    ++counts.samples_in;
    if (bound[ch] && events) events->on_sample(ch, level ? 1.0 : 0.0, t);
  }

  // ---- open and close ------------------------------------------------------------------------

  // Requests one input line for edge events; errors name the channel, line and chip.
  void request_input(std::size_t i) {
    const auto& in = settings.inputs[i];
    unsigned off = 0;
    try {
      off = chip.resolve(in.line.text());
    } catch (const GpioError& e) {
      throw GpioError("input '" + in.channel + "': " + e.what());
    }
    auto line = native(chip).get_line(off);
    try {
      line.request({settings.consumer, gpiod::line_request::EVENT_BOTH_EDGES, flags_of(in.bias, in.active_low)});
    } catch (const std::exception& e) {
      throw GpioError(busy_text("input '" + in.channel + "'", in.line.text(), line, e));
    }
    inputs[i].line = line;
  }

  std::string busy_text(const std::string& what, const std::string& line_text, const gpiod::line& line, const std::exception& e) {
    std::string who;
    try {
      if (line.is_used() && !line.consumer().empty()) who = " (used by '" + line.consumer() + "')";
    } catch (const std::exception&) {
    }
    return what + ": cannot request line " + line_text + " of chip " + chip.describe() + ": " + gpio_error_text(e) + who;
  }

  void request_matrix(std::size_t m) {
    const auto& ms = settings.matrices[m];
    std::vector<OutputLine> rows;
    const bool released = ms.idle_rows == IdleRows::released;
    for (const auto& r : ms.rows) rows.push_back({r.text(), ms.active_low, false, released && ms.active_low, released && !ms.active_low});
    try {
      matrices[m].rows = OutputLines::request(chip, rows, settings.consumer);
    } catch (const GpioError& e) {
      throw GpioError("matrix '" + ms.name + "' rows: " + e.what());
    }
    gpiod::line_bulk cols;
    try {
      for (const auto& c : ms.columns) cols.append(native(chip).get_line(chip.resolve(c.text())));
    } catch (const GpioError& e) {
      throw GpioError("matrix '" + ms.name + "' columns: " + e.what());
    }
    try {
      cols.request({settings.consumer, gpiod::line_request::DIRECTION_INPUT, flags_of(ms.bias, ms.active_low)});
    } catch (const std::exception& e) {
      std::string names;
      for (const auto& c : ms.columns) names += (names.empty() ? "" : ", ") + c.text();
      throw GpioError("matrix '" + ms.name + "' columns: cannot request lines " + names + " of chip " + chip.describe() + ": " +
                      gpio_error_text(e));
    }
    matrices[m].columns = cols;
  }

  void request_outputs() {
    if (settings.outputs.empty()) return;
    std::vector<OutputLine> lines;
    for (std::size_t o = 0; o < settings.outputs.size(); ++o) {
      const auto& os = settings.outputs[o];
      lines.push_back({os.line.text(), os.active_low, output_values[o].value_or(false), os.open_drain, false});
    }
    try {
      outputs = OutputLines::request(chip, lines, settings.consumer);
    } catch (const GpioError& e) {
      throw GpioError(std::string("outputs: ") + e.what());
    }
  }

  void open() {
    if (stopped) return;
    try {
      chip = GpioChip::open(settings.chip);
      for (std::size_t i = 0; i < inputs.size(); ++i) request_input(i);
      for (std::size_t m = 0; m < matrices.size(); ++m) request_matrix(m);
      request_outputs();
    } catch (const std::exception& e) {
      close();
      ++counts.errors;
      set_state(DeviceState::offline, e.what());
      schedule_retry();
      return;
    }
    open_now = true;
    outputs_dirty = false;  // requested with the latest values
    if (life.opened()) ++counts.reconnects;
    set_state(DeviceState::online, "open on " + chip.describe());
    if (!deliver_start_levels()) return;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      inputs[i].stream.emplace(*loop, inputs[i].line.event_get_fd());
      arm_input(i);
    }
    for (std::size_t m = 0; m < matrices.size(); ++m) start_matrix(m);
    arm_presence();
  }

  // What every input reads now, delivered as it is: the panel matches the switches at start.
  bool deliver_start_levels() {
    const auto now = Clock::now();
    try {
      for (std::size_t i = 0; i < inputs.size(); ++i) {
        const bool level = inputs[i].line.get_value() != 0;
        inputs[i].debouncer.reset(level);
        sample(table.input(i), level, now);
      }
    } catch (const std::exception& e) {
      lost(std::string("reading inputs on chip ") + chip.describe() + ": " + gpio_error_text(e));
      return false;
    }
    return true;
  }

  // Gives every line back; safe to call on a half-open device and on a vanished chip.
  void close() {
    ++generation;
    open_now = false;
    for (auto& in : inputs) {
      if (in.stream) {
        in.stream->release();  // the fd is libgpiod's: deregister it, never close it here
        in.stream.reset();
      }
      try {
        if (in.line && in.line.is_requested()) in.line.release();
      } catch (const std::exception&) {
      }
      in.line = gpiod::line();
    }
    for (auto& m : matrices) {
      if (m.timer) m.timer->cancel();
      m.rows.release();
      try {
        if (!m.columns.empty()) m.columns.release();
      } catch (const std::exception&) {
      }
      m.columns = gpiod::line_bulk();
      m.scan.reset();
    }
    outputs.release();
    if (debounce_timer) debounce_timer->cancel();
    if (presence_timer) presence_timer->cancel();
    chip = GpioChip();
  }

  void lost(const std::string& reason) {
    ++counts.errors;
    close();
    set_state(DeviceState::offline, reason);
    schedule_retry();
  }

  void schedule_retry() {
    life.retry_later(weak_from_this(), &GpioDriverImpl::open);
  }

  void arm_presence() {
    presence_timer->expires_after(kPresenceCheck);
    presence_timer->async_wait([w = weak_from_this(), g = generation](const boost::system::error_code& ec) {
      auto self = w.lock();
      if (!self || ec || self->generation != g || self->stopped) return;
      if (!self->chip.present()) {
        const auto& spec = self->settings.chip;
        const bool named = spec == self->chip.name() || spec == self->chip.label();
        return self->lost("chip " + self->chip.describe() + (named ? "" : " ('" + spec + "')") + " vanished");
      }
      self->arm_presence();
    });
  }

  // ---- inputs --------------------------------------------------------------------------------

  void arm_input(std::size_t i) {
    inputs[i].stream->async_wait(asio::posix::descriptor_base::wait_read,
                                 [w = weak_from_this(), i, g = generation](const boost::system::error_code& ec) {
                                   auto self = w.lock();
                                   if (!self || self->generation != g || self->stopped) return;
                                   self->on_readable(i, ec);
                                 });
  }

  void on_readable(std::size_t i, const boost::system::error_code& ec) {
    if (ec == asio::error::operation_aborted) return;
    const auto& in = settings.inputs[i];
    if (ec) return lost("input '" + in.channel + "' (line " + in.line.text() + "): wait: " + ec.message());
    auto& input = inputs[i];
    try {
      bool drained = false;
      for (int round = 0; round < kMaxReadsPerWakeup; ++round) {
        if (!input.line.event_wait(std::chrono::nanoseconds(0))) {
          drained = true;
          break;
        }
        for (const auto& e : input.line.event_read_multiple()) {
          const bool level = e.event_type == gpiod::line_event::RISING_EDGE;
          if (auto c = input.debouncer.feed(level, event_time(e.timestamp))) sample(table.input(i), c->level, c->t);
        }
      }
      // The kernel keeps 16 edges per line and drops newer ones while full: an edge storm (a
      // chattering contact, an encoder spun while the loop was busy) can end the events on a
      // level the line has left, and the switch would read wrong until it moves again. Once
      // every kept edge is read, the line's own level says where it is (an edge after it is
      // read next time, at the same level: no change).
      if (drained && input.debouncer.known()) {
        const bool level = input.line.get_value() != 0;
        if (level != input.debouncer.latest())
          if (auto c = input.debouncer.feed(level, Clock::now())) sample(table.input(i), c->level, c->t);
      }
    } catch (const std::exception& e) {
      return lost("input '" + in.channel + "' (line " + in.line.text() + " of chip " + chip.describe() + "): " + gpio_error_text(e));
    }
    arm_debounce();
    arm_input(i);
  }

  // One timer for every input's pending level: it fires at the earliest deadline.
  void arm_debounce() {
    std::optional<Clock::time_point> next;
    for (const auto& in : inputs)
      if (auto d = in.debouncer.deadline(); d && (!next || *d < *next)) next = d;
    if (!next) return;
    debounce_timer->expires_at(*next);
    debounce_timer->async_wait([w = weak_from_this(), g = generation](const boost::system::error_code& ec) {
      auto self = w.lock();
      if (!self || ec || self->generation != g || self->stopped) return;
      const auto now = Clock::now();
      for (std::size_t i = 0; i < self->inputs.size(); ++i)
        if (auto c = self->inputs[i].debouncer.poll(now)) self->sample(self->table.input(i), c->level, c->t);
      self->arm_debounce();
    });
  }

  // ---- matrix --------------------------------------------------------------------------------

  void start_matrix(std::size_t m) {
    auto& mx = matrices[m];
    try {
      mx.rows.set_values(mx.scan.row_levels());
    } catch (const std::exception& e) {
      return lost("matrix '" + settings.matrices[m].name + "': " + e.what());
    }
    if (!mx.timer) mx.timer.emplace(*loop);
    mx.next_tick = Clock::now() + mx.tick;
    arm_matrix(m);
  }

  void arm_matrix(std::size_t m) {
    auto& mx = matrices[m];
    mx.timer->expires_at(mx.next_tick);
    mx.timer->async_wait([w = weak_from_this(), m, g = generation](const boost::system::error_code& ec) {
      auto self = w.lock();
      if (!self || ec || self->generation != g || self->stopped) return;
      self->scan_tick(m);
    });
  }

  void scan_tick(std::size_t m) {
    auto& mx = matrices[m];
    const auto now = Clock::now();
    std::vector<bool> pressed;
    try {
      for (int v : mx.columns.get_values()) pressed.push_back(v != 0);
      const std::size_t row = mx.scan.row();
      for (const auto& k : mx.scan.columns_read(pressed, now)) sample(table.key(m, row, k.column), k.pressed, k.t);
      mx.rows.set_values(mx.scan.row_levels());
    } catch (const std::exception& e) {
      return lost("matrix '" + settings.matrices[m].name + "' on chip " + chip.describe() + ": " + gpio_error_text(e));
    }
    // Keep the pace without drift; after a stall (a busy loop) start again from now.
    mx.next_tick += mx.tick;
    if (mx.next_tick < now) mx.next_tick = now + mx.tick;
    arm_matrix(m);
  }

  // ---- outputs -------------------------------------------------------------------------------

  void write(ChannelId ch, double v) {
    if (ch >= table.all().size() || table.all()[ch].kind != GpioChannel::Kind::output) return;
    const auto o = table.all()[ch].index;
    output_values[o] = v >= 0.5;
    outputs_dirty = true;  // driven by flush(); offline: on reopen (requested with these values)
  }

  // One change set: every output line set at once, in one ioctl, so lamps that change together
  // change together.
  void flush() {
    if (!outputs_dirty || !open_now || !outputs) return;
    outputs_dirty = false;
    std::vector<bool> on = outputs.values();
    for (std::size_t o = 0; o < output_values.size(); ++o)
      if (output_values[o]) on[o] = *output_values[o];
    if (on == outputs.values()) return;
    try {
      outputs.set_values(on);
      ++counts.writes_out;
    } catch (const std::exception& e) {
      lost(std::string("outputs: ") + e.what());
    }
  }

  void stop() {
    stopped = true;
    life.stop();
    flush();  // the last change set the daemon wrote
    if (memory)
      for (std::size_t o = 0; o < output_values.size(); ++o)
        if (output_values[o]) memory->put(memory_key(o), *output_values[o] ? 1.0 : 0.0);
    close();
    set_state(DeviceState::offline, "stopped");
  }

  // The contract's calls (PimplDriver forwards them here).
  drivers::BindResult bind_input(std::string_view channel) { return bind(channel, drivers::Direction::input); }
  drivers::BindResult bind_output(std::string_view channel) { return bind(channel, drivers::Direction::output); }

  // Joined the loop (PimplDriver::start): the timers on it, then the first open.
  void start() {
    debounce_timer.emplace(*loop);
    presence_timer.emplace(*loop);
    open();
  }

  // A lamp or LED has nothing to stop: it keeps the level last written (write 0 to turn it off).
  void release(ChannelId) {}

  DeviceState state() const { return life.state(); }
  drivers::Counters counters() const { return counts; }

  drivers::ChannelTraits traits(std::string_view) const {
    drivers::ChannelTraits t;
    t.kind = drivers::ChannelTraits::Kind::binary;  // every GPIO channel is a line: 0 or 1
    return t;
  }

  std::vector<drivers::ChannelInfo> channels() const {
    std::vector<drivers::ChannelInfo> out;
    for (const auto& c : table.all()) out.push_back(c.info());
    return out;
  }
};

GpioDriver::GpioDriver(std::string name, GpioSettings settings, std::shared_ptr<drivers::DriverMemory> memory)
    : PimplDriver(std::make_shared<GpioDriverImpl>(std::move(name), std::move(settings), std::move(memory))) {}

std::unique_ptr<drivers::Driver> make_gpio_driver(std::string name, const GpioSettings& settings,
                                                  std::shared_ptr<drivers::DriverMemory> memory) {
  return std::make_unique<GpioDriver>(std::move(name), settings, std::move(memory));
}

}  // namespace pb::gpio

template class pb::drivers::PimplDriver<pb::gpio::GpioDriverImpl>;
