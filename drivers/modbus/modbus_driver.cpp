#include "drivers/modbus/modbus_driver.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>

#include <algorithm>
#include <atomic>
#include <mutex>

#include "drivers/modbus/value_codec.hpp"

namespace pb::modbus {

// Events cross from the worker thread to the loop through one queue and at most one posted
// handler at a time, and the handler drains everything queued. When exchanges are fast (a
// saturated TCP link answers in ~20 us), waking the loop for each one would cost more CPU than
// the exchange itself, so after a delivery the next one waits until kBatchWindow has passed,
// the worker is about to sleep, or the next exchange is expected to be slow: the added latency
// is bounded by the window, and at panel poll rates every sample goes out at once.
struct ModbusDriver::Relay {
  struct Event {
    enum Kind : std::uint8_t { sample, stale, state, fault } kind;
    std::size_t channel = 0;
    double value = 0;
    std::chrono::steady_clock::time_point t{};
    drivers::DeviceState device_state{};
    std::string reason;
  };

  boost::asio::io_context* loop = nullptr;
  drivers::DriverEvents* events = nullptr;
  std::vector<drivers::Sample> samples;  // drain()'s current batch (loop thread; capacity kept)
  std::atomic<bool> alive{true};  // false after stop(): handlers still queued then do nothing
  mutable std::mutex mutex;       // guards everything below
  drivers::DeviceState state = drivers::DeviceState::offline;
  std::string reason = "not started";
  std::vector<Event> queue;
  bool posted = false;

  std::chrono::steady_clock::time_point last_post{};

  // Worker thread; `lk` holds `mutex`. Posts the drain if none is pending and the window
  // since the last one has passed (or `force`).
  void post_if_due(const std::shared_ptr<Relay>& self, bool force, std::unique_lock<std::mutex>& lk) {
    if (posted || queue.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_post < kBatchWindow) return;
    posted = true;
    last_post = now;
    lk.unlock();
    boost::asio::post(*loop, [self] { self->drain(); });
  }

  // Loop thread.
  void drain() {
    std::vector<Event> batch;
    {
      std::lock_guard lk(mutex);
      batch.swap(queue);
      posted = false;
    }
    // The samples of one reply (same time stamp, in a row) are one batch: one propagation.
    for (std::size_t i = 0; i < batch.size() && alive;) {
      const auto& e = batch[i];
      if (e.kind == Event::sample) {
        samples.clear();
        std::size_t j = i;
        for (; j < batch.size() && batch[j].kind == Event::sample && batch[j].t == e.t; ++j)
          samples.push_back({drivers::ChannelId(batch[j].channel), batch[j].value});
        events->on_samples(samples, e.t);
        i = j;
        continue;
      }
      switch (e.kind) {
        case Event::sample: break;
        case Event::stale: events->on_stale(drivers::ChannelId(e.channel)); break;
        case Event::state: events->on_state(e.device_state, e.reason); break;
        case Event::fault: events->on_fault(e.reason); break;
      }
      ++i;
    }
  }
};

ModbusDriver::ModbusDriver(std::string device_name, ModbusSettings settings)
    : name_(std::move(device_name)),
      settings_(std::move(settings)),
      output_slot_(settings_.channels.size(), -1),
      relay_(std::make_shared<Relay>()) {}

ModbusDriver::~ModbusDriver() { stop(); }

drivers::BindResult ModbusDriver::bind(std::string_view channel, drivers::Direction d) {
  const char* want = d == drivers::Direction::input ? "input" : "output";
  std::string valid;
  for (const auto& c : settings_.channels)
    if (c.direction == d) valid += (valid.empty() ? "" : ", ") + c.name;
  if (valid.empty()) valid = "none (no channel has direction " + std::string(want) + ")";
  for (std::size_t i = 0; i < settings_.channels.size(); ++i) {
    const auto& c = settings_.channels[i];
    if (c.name != channel) continue;
    if (c.direction != d)
      return "device '" + name_ + "': channel '" + c.name + "' (" + describe(c) + ") is an " +
             (d == drivers::Direction::input ? "output" : "input") + ", not an " + want + "; " + want + "s: " + valid;
    auto& list = d == drivers::Direction::input ? inputs_ : outputs_;
    if (std::find(list.begin(), list.end(), i) == list.end()) {
      if (d == drivers::Direction::output) output_slot_[i] = int(outputs_.size());
      list.push_back(i);
    }
    return drivers::ChannelId(i);
  }
  return "device '" + name_ + "': no " + want + " channel '" + std::string(channel) + "'; " + want + "s: " + valid;
}

drivers::BindResult ModbusDriver::bind_input(std::string_view channel) { return bind(channel, drivers::Direction::input); }
drivers::BindResult ModbusDriver::bind_output(std::string_view channel) { return bind(channel, drivers::Direction::output); }

void ModbusDriver::start(boost::asio::io_context& loop, drivers::DriverEvents& events) {
  if (worker_) return;
  relay_->loop = &loop;
  relay_->events = &events;
  auto relay = relay_;
  WorkerCallbacks cb;
  using Event = Relay::Event;
  cb.samples = [relay](std::vector<Sample> samples, std::chrono::steady_clock::time_point t) {
    std::unique_lock lk(relay->mutex);
    for (std::size_t i = 0; i + 1 < samples.size(); ++i)
      relay->queue.push_back({Event::sample, samples[i].channel, samples[i].value, t, {}, {}});
    relay->queue.push_back({Event::sample, samples.back().channel, samples.back().value, t, {}, {}});
    relay->post_if_due(relay, false, lk);
  };
  cb.stale = [relay](std::vector<std::size_t> channels) {
    std::unique_lock lk(relay->mutex);
    for (auto c : channels) relay->queue.push_back({Event::stale, c, 0, {}, {}, {}});
    relay->post_if_due(relay, false, lk);
  };
  const std::string prefix = "device '" + name_ + "' ";
  cb.state = [relay, prefix](drivers::DeviceState s, std::string reason) {
    std::unique_lock lk(relay->mutex);
    relay->state = s;
    relay->reason = prefix + reason;
    relay->queue.push_back({Event::state, 0, 0, {}, s, prefix + reason});
    relay->post_if_due(relay, true, lk);
  };
  cb.flush = [relay](bool force) {
    std::unique_lock lk(relay->mutex);
    relay->post_if_due(relay, force, lk);
  };
  cb.reason = [relay, prefix](std::string reason) {
    std::lock_guard lk(relay->mutex);
    relay->reason = prefix + reason;
  };
  cb.fault = [relay](std::string text) {
    std::unique_lock lk(relay->mutex);
    relay->queue.push_back({Event::fault, 0, 0, {}, {}, std::move(text)});
    relay->post_if_due(relay, true, lk);
  };
  worker_ = std::make_unique<BusWorker>(settings_, inputs_, outputs_, std::move(cb), counters_);
  flush();  // what was written before start()
  worker_->start();
}

void ModbusDriver::write(drivers::ChannelId channel, double value) {
  if (channel >= output_slot_.size() || output_slot_[channel] < 0) {
    ++counters_.dropped;  // not a bound output: the daemon's mistake, but never a throw
    return;
  }
  const auto raw = encode(settings_.channels[channel], value);
  if (!raw) {
    ++counters_.dropped;
    return;
  }
  // Staged until flush(): a change set reaches the worker whole, so it is never written in
  // parts (the worker could otherwise take the first value before the second arrived).
  staged_.resize(outputs_.size());
  staged_[std::size_t(output_slot_[channel])] = raw;
}

void ModbusDriver::flush() {
  if (!worker_ || staged_.empty()) return;  // before start(): handed over by start()
  std::vector<std::pair<std::size_t, RawValue>> set;
  for (std::size_t slot = 0; slot < staged_.size(); ++slot)
    if (staged_[slot]) set.emplace_back(slot, *staged_[slot]);
  staged_.clear();
  worker_->write_set(set);
}

std::vector<std::string> ModbusDriver::refused_channels() const {
  std::vector<std::string> out;
  if (worker_)
    for (auto i : worker_->refused_channels()) out.push_back(settings_.channels[i].name);
  return out;
}

void ModbusDriver::stop() {
  if (!worker_) return;
  flush();
  worker_->stop();
  worker_.reset();
  relay_->alive = false;
  std::lock_guard lk(relay_->mutex);
  relay_->state = drivers::DeviceState::offline;
  relay_->reason = "device '" + name_ + "' stopped";
}

drivers::DeviceState ModbusDriver::state() const {
  std::lock_guard lk(relay_->mutex);
  return relay_->state;
}

std::string ModbusDriver::reason() const {
  std::lock_guard lk(relay_->mutex);
  return relay_->reason;
}

drivers::Counters ModbusDriver::counters() const {
  drivers::Counters c;
  c.samples_in = counters_.samples_in;
  c.writes_out = counters_.writes_out;
  c.errors = counters_.errors;
  c.reconnects = counters_.reconnects;
  c.dropped = counters_.dropped;
  return c;
}

drivers::ChannelTraits ModbusDriver::traits(std::string_view channel) const {
  drivers::ChannelTraits t;
  for (const auto& c : settings_.channels)
    if (c.name == channel)
      t.kind = c.type == ValueType::boolean ? drivers::ChannelTraits::Kind::binary : drivers::ChannelTraits::Kind::analog;
  return t;
}

std::vector<drivers::ChannelInfo> ModbusDriver::channels() const {
  std::vector<drivers::ChannelInfo> out;
  for (const auto& c : settings_.channels) out.push_back({c.name, c.direction, describe(c)});
  return out;
}

std::vector<UnitStatus> ModbusDriver::units() const { return worker_ ? worker_->units() : std::vector<UnitStatus>{}; }

std::size_t ModbusDriver::planned_reads() const { return worker_ ? worker_->planned_reads() : 0; }

std::unique_ptr<drivers::Driver> make_modbus_driver(std::string device_name, const ModbusSettings& settings) {
  return std::make_unique<ModbusDriver>(std::move(device_name), settings);
}

}  // namespace pb::modbus
