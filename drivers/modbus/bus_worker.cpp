#include "drivers/modbus/bus_worker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "drivers/modbus/value_codec.hpp"
#include "drivers/modbus/write_batcher.hpp"

namespace pb::modbus {
namespace {

constexpr auto kMaxLag = std::chrono::milliseconds(20);
constexpr std::uint32_t kOutputRequest = 0x80000000u;  // health request ids: reads i, outputs this|j

HealthPolicy policy_of(const ModbusSettings& s) { return {s.offline_after, s.reconnect.first, s.reconnect.max}; }

std::vector<WriteQueue::Clock::duration> min_periods(const ModbusSettings& s, const std::vector<std::size_t>& outs) {
  std::vector<WriteQueue::Clock::duration> p;
  for (auto i : outs) p.push_back(s.channels[i].min_period);
  return p;
}

bool same_value(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace

BusWorker::BusWorker(const ModbusSettings& settings, std::vector<std::size_t> inputs,
                     std::vector<std::size_t> outputs, WorkerCallbacks callbacks, WorkerCounters& counters)
    : settings_(settings),
      outputs_(std::move(outputs)),
      callbacks_(std::move(callbacks)),
      counters_(counters),
      link_(settings),
      queue_(min_periods(settings, outputs_)),
      last_(settings.channels.size()),
      bus_backoff_(settings.reconnect.first, settings.reconnect.max) {
  const auto now = Clock::now();
  for (auto& r : plan_reads(settings.channels, inputs, limits_of(settings))) {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / r.poll_hz));
    reads_.push_back({std::move(r), period, now, Backoff(settings.reconnect.first, settings.reconnect.max)});
  }
  for (const auto& u : settings.units) {
    Unit unit{UnitHealth(policy_of(settings)), {}};
    unit.status.id = u.id;
    units_.emplace(u.id, std::move(unit));
  }
}

BusWorker::~BusWorker() { stop(); }

void BusWorker::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void BusWorker::write(std::size_t output_slot, const RawValue& value) {
  {
    std::lock_guard lk(mutex_);
    queue_.set(output_slot, value);
  }
  wake_.notify_one();
}

void BusWorker::write_set(const std::vector<std::pair<std::size_t, RawValue>>& values) {
  if (values.empty()) return;
  {
    std::lock_guard lk(mutex_);
    for (const auto& [slot, value] : values) queue_.set(slot, value);
  }
  wake_.notify_one();
}

std::size_t BusWorker::planned_reads() const {
  std::lock_guard lk(mutex_);
  return reads_.size();
}

std::vector<std::size_t> BusWorker::refused_channels() const {
  std::lock_guard lk(mutex_);
  std::vector<std::size_t> out;
  for (const auto& r : reads_)
    if (r.refused) out.insert(out.end(), r.read.channels.begin(), r.read.channels.end());
  std::sort(out.begin(), out.end());
  return out;
}

void BusWorker::stop() {
  {
    std::lock_guard lk(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

std::vector<UnitStatus> BusWorker::units() const {
  std::lock_guard lk(mutex_);
  std::vector<UnitStatus> out;
  for (const auto& [id, u] : units_) {
    auto s = u.status;
    s.state = u.health.state();
    s.consecutive_failures = u.health.consecutive_failures();
    out.push_back(s);
  }
  return out;
}

void BusWorker::run() {
  std::unique_lock lk(mutex_);
  publish_state(link_.description() + ": connecting");
  while (!stopping_) {
    // Hold samples back only while exchanges are quick: before a slow one, deliver.
    callbacks_.flush(last_exchange_ > kBatchWindow);
    if (!ensure_connected(lk)) continue;
    const auto now = Clock::now();
    if (do_writes(lk, now, false)) continue;
    if (do_read(lk, now)) continue;
    callbacks_.flush(true);  // nothing is held back while the worker sleeps
    wake_.wait_until(lk, next_wake());
  }
  callbacks_.flush(true);
  // The daemon has written park values just before stop(): put them on the device once,
  // ignoring min_period, if the bus is (or can be) up.
  if (!link_.connected()) {
    lk.unlock();
    const auto r = link_.connect();
    lk.lock();
    if (r.outcome == Outcome::ok) queue_.forget_device();
  }
  if (link_.connected()) do_writes(lk, Clock::time_point::max(), true);
  link_.close();
}

bool BusWorker::ensure_connected(std::unique_lock<std::mutex>& lk) {
  if (link_.connected()) return true;
  if (Clock::now() < reconnect_at_) {
    callbacks_.flush(true);
    wake_.wait_until(lk, reconnect_at_);
    return false;
  }
  lk.unlock();
  const auto r = link_.connect();
  lk.lock();
  if (r.outcome != Outcome::ok) {
    ++counters_.errors;
    reconnect_at_ = Clock::now() + bus_backoff_.next();
    publish_state(r.message);
    return false;
  }
  if (ever_connected_) ++counters_.reconnects;
  ever_connected_ = true;
  // The device may have restarted and lost its outputs: write every one of them again.
  queue_.forget_device();
  for (auto& [id, u] : units_) u.health.reset();
  const auto now = Clock::now();
  for (auto& r2 : reads_) r2.next_due = now;
  publish_state(link_.description() + ": connected, asking the units");
  return true;
}

bool BusWorker::do_writes(std::unique_lock<std::mutex>& lk, Clock::time_point now, bool final_flush) {
  std::vector<WriteItem> items, fillers;
  const auto real_now = Clock::now();
  const auto due = queue_.due(now);
  for (auto slot : due) {
    const auto& ch = settings_.channels[outputs_[slot]];
    if (!final_flush && !unit(ch.unit).health.may_exchange(real_now)) continue;
    items.push_back({slot, &ch, queue_.desired(slot)});
  }
  if (items.empty()) return false;
  // Outputs already on the device may close a gap between due ones (written again with the
  // value they have); not those with a min_period, which may guard a register the device
  // stores on every write.
  for (std::size_t slot = 0; slot < queue_.size(); ++slot)
    if (auto v = queue_.settled(slot); v && queue_.min_period(slot) == Clock::duration::zero())
      fillers.push_back({slot, &settings_.channels[outputs_[slot]], *v});
  for (const auto& batch : batch_writes(std::move(items), std::move(fillers))) {
    lk.unlock();
    const auto r = link_.write(batch);
    lk.lock();
    const auto t = Clock::now();
    for (const auto& it : batch.items) {
      if (r.outcome == Outcome::ok) queue_.written(it.output, it.value, t);
      else queue_.failed(it.output, t, settings_.reconnect.first);
    }
    if (r.outcome == Outcome::ok) ++counters_.writes_out;
    record(batch.unit, kOutputRequest | std::uint32_t(batch.items.front().output), r, t);
    if (r.outcome == Outcome::disconnected) {
      lost_connection(r.message);
      return true;
    }
    if (final_flush == false && stopping_) return true;
  }
  return true;
}

bool BusWorker::do_read(std::unique_lock<std::mutex>& lk, Clock::time_point now) {
  Request* best = nullptr;
  std::size_t best_index = 0;
  for (std::size_t i = 0; i < reads_.size(); ++i) {
    auto& r = reads_[i];
    if (r.next_due > now || !unit(r.read.unit).health.may_exchange(now)) continue;
    if (!best || r.next_due < best->next_due) {
      best = &r;
      best_index = i;
    }
  }
  if (!best) return false;
  // Only this thread changes reads_ (splitting refused ones, below, with the lock held): the
  // copy is what is asked while the lock is released.
  const PlannedRead read = best->read;
  const bool retry = unit(read.unit).health.state() == drivers::DeviceState::online;
  auto& words = words_;
  LinkResult r;
  int retried = 0;
  lk.unlock();
  for (;; ++retried) {
    r = link_.read(read.unit, read.table, read.start, read.count, words);
    // Retry only a unit that was fine: one lost frame should not make it degraded, but a
    // unit already failing would make every retry cost the others another timeout.
    if (r.outcome != Outcome::no_answer || !retry || retried >= settings_.retries) break;
  }
  const auto t = Clock::now();
  last_exchange_ = t - now;
  lk.lock();
  counters_.errors += std::uint64_t(retried);  // the attempts a retry made up for still count
  unit(read.unit).status.failures += std::uint64_t(retried);
  auto& req = reads_[best_index];
  // Keep the cadence through small delays (a busy machine wakes the thread late); a request
  // further behind than kMaxLag or a period (a slow or dead unit) restarts from now instead
  // of firing a catch-up burst that would crowd out the others.
  req.next_due += req.period;
  if (req.next_due + std::max<Clock::duration>(req.period, kMaxLag) < t) req.next_due = t;
  record(read.unit, std::uint32_t(best_index), r, t, r.outcome == Outcome::exception);
  if (r.outcome == Outcome::ok && req.refused) {
    // A refused channel answers again (the unit was reconfigured): back to its poll rate. The
    // unit's health clears the refusal; the device's state change says so.
    req.refused = false;
    req.backoff.reset();
  }
  if (r.outcome == Outcome::ok) {
    ++counters_.reads;
    std::vector<Sample> samples;
    for (auto ci : read.channels) {
      const auto& ch = settings_.channels[ci];
      const double v = decode(ch, std::span(words).subspan(std::size_t(ch.address - read.start)));
      // Deliver on change (and the first value after a stale period): a polled register
      // repeats itself, and consumers only care when it moves.
      if (last_[ci] && same_value(*last_[ci], v)) continue;
      last_[ci] = v;
      samples.push_back({ci, v});
    }
    if (!samples.empty()) {
      counters_.samples_in += samples.size();
      callbacks_.samples(std::move(samples), t);
    }
  } else {
    mark_stale(read);
    if (r.outcome == Outcome::exception) refused(best_index, r, t);
    if (r.outcome == Outcome::disconnected) lost_connection(r.message);
  }
  return true;
}

void BusWorker::refused(std::size_t i, const LinkResult& r, Clock::time_point now) {
  if (reads_[i].read.channels.size() > 1) {
    // Which addresses are refused is not known yet: ask each half at once.
    auto [lower, upper] = split_read(reads_[i].read, settings_.channels);
    const auto period = reads_[i].period;
    reads_[i].read = std::move(lower);
    reads_[i].next_due = now;
    reads_.push_back({std::move(upper), period, now, Backoff(settings_.reconnect.first, settings_.reconnect.max)});
    return;
  }
  auto& req = reads_[i];
  req.next_due = std::max(req.next_due, now + req.backoff.next());
  if (req.refused) return;  // reported when it was first refused
  req.refused = true;
  const auto& ch = settings_.channels[req.read.channels.front()];
  const auto max_s = std::chrono::duration<double>(settings_.reconnect.max).count();
  char backoff[32];
  std::snprintf(backoff, sizeof backoff, "%g", max_s);
  fault("refused " + ch.name,
        unit_name(settings_, req.read.unit) + " refuses to read " + to_string(req.read.table) + " " +
            std::to_string(ch.address) + (span_of(ch) > 1 ? ".." + std::to_string(ch.address + span_of(ch) - 1) : "") +
            " (channel '" + ch.name + "'): " + r.message + "; its value stays unknown (what reads it rests at park), " +
            "asked again with backoff up to " + backoff + " s; the other channels keep their poll rate. Check the " +
            "address against the unit's register map",
        now);
}

void BusWorker::record(int unit_id, std::uint32_t request, const LinkResult& r, Clock::time_point now, bool quiet) {
  auto& u = unit(unit_id);
  std::string reason, kind;
  switch (r.outcome) {
    case Outcome::ok:
      u.health.on_success(request, now);
      bus_backoff_.reset();
      break;
    case Outcome::no_answer:
      ++counters_.errors;
      ++u.status.failures;
      u.health.on_failure(now);
      reason = unit_name(settings_, unit_id) + ": " + r.message;
      kind = "no answer " + std::to_string(unit_id) + " " + r.message;
      break;
    case Outcome::exception:
      ++counters_.errors;
      ++u.status.exceptions;
      u.health.on_exception(request, now);
      reason = unit_name(settings_, unit_id) + " refused a request: " + r.message;
      kind = "exception " + std::to_string(unit_id) + " " + std::to_string(request) + " " + r.message;
      break;
    case Outcome::disconnected:
      return;  // lost_connection() reports it
  }
  // A fault the device's state does not show (it was degraded already, or stays so) is still
  // news: logged, rate-limited per kind.
  if (!publish_state(reason) && !kind.empty() && !quiet) fault(kind, reason, now);
}

void BusWorker::fault(const std::string& kind, const std::string& text, Clock::time_point now) {
  if (!callbacks_.fault) return;
  if (auto t = faults_.admit(kind, text, now)) callbacks_.fault(link_.description() + ": " + *t);
}

void BusWorker::lost_connection(const std::string& reason) {
  ++counters_.errors;
  link_.close();
  reconnect_at_ = Clock::now() + bus_backoff_.next();
  for (auto& r : reads_) mark_stale(r.read);
  publish_state(link_.description() + ": " + reason);
}

void BusWorker::mark_stale(const PlannedRead& read) {
  std::vector<std::size_t> stale;
  for (auto ci : read.channels)
    if (last_[ci]) {
      last_[ci].reset();
      stale.push_back(ci);
    }
  if (!stale.empty()) callbacks_.stale(std::move(stale));
}

BusWorker::Clock::time_point BusWorker::next_wake() const {
  auto wake = Clock::time_point::max();
  auto available = [&](int unit_id, Clock::time_point t) {
    const auto& h = units_.at(unit_id).health;
    return h.may_exchange(t) ? t : std::max(t, h.retry_at());
  };
  for (const auto& r : reads_) wake = std::min(wake, available(r.read.unit, r.next_due));
  for (std::size_t slot = 0; slot < queue_.size(); ++slot)
    if (auto due = queue_.due_at(slot))  // a write waits for its min_period and its unit's backoff
      wake = std::min(wake, available(settings_.channels[outputs_[slot]].unit, *due));
  // Bounded, so that a clock jump or a missed notification costs at most this much.
  return std::min(wake, Clock::now() + std::chrono::seconds(1));
}

std::string BusWorker::summary() const {
  std::string out;
  for (const auto& [id, u] : units_)
    if (u.health.state() != drivers::DeviceState::online)
      out += (out.empty() ? "" : ", ") + unit_name(settings_, id) + " " + drivers::to_string(u.health.state());
  return link_.description() + (out.empty() ? ": every unit answers" : ": " + out);
}

bool BusWorker::publish_state(std::string reason) {
  std::vector<drivers::DeviceState> states;
  for (const auto& [id, u] : units_) states.push_back(u.health.state());
  const auto s = combine_states(link_.connected(), states);
  if (reason.empty() && published_ == s) return false;  // nothing new to say
  if (reason.empty()) reason = summary();
  if (published_ == s) {
    // Same state, newer cause (e.g. "connection refused" after "connecting"): keep the
    // reason current for `monitor` without repeating the state event.
    if (s != drivers::DeviceState::online && callbacks_.reason) callbacks_.reason(reason);
    return false;
  }
  published_ = s;
  callbacks_.state(s, reason);
  return true;
}

}  // namespace pb::modbus
