#include "drivers/pca9685/pca9685_driver.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <algorithm>
#include <bitset>
#include <chrono>
#include <cstdio>
#include <functional>
#include <optional>
#include <thread>

#include "drivers/pca9685/i2c_dev.hpp"
#include "drivers/pca9685/i2c_worker.hpp"
#include "drivers/pca9685/pca9685_image.hpp"
#include "drivers/pca9685/pca9685_init_sequence.hpp"
#include "drivers/pca9685/pca9685_registers.hpp"
#include "drivers/pca9685/pca9685_update_planner.hpp"
#include "drivers/common/device_lifecycle.hpp"
#include "drivers/common/pimpl_driver_calls.hpp"

namespace pb::i2c {

namespace asio = boost::asio;
using drivers::ChannelId;
using drivers::DeviceState;
namespace chip = pca9685;
using chip::InitStep;

// How long stop() waits for the bus to take the park values. A healthy bus needs a few ms
// (all sixteen channels are 6 ms at 100 kHz); a hung one holds each transfer for the adapter's
// timeout (about 1 s on a Pi), and a stop or a reload must not wait for it.
constexpr std::chrono::milliseconds kStopWait{1000};

namespace {
// "pca9685 0x40 on /dev/i2c-1": how the states of this chip begin.
std::string chip_label(const Pca9685Settings& s) {
  char text[64];
  std::snprintf(text, sizeof text, "pca9685 0x%02X on %s", s.address, s.bus.c_str());
  return text;
}
}  // namespace

struct Pca9685DriverImpl : std::enable_shared_from_this<Pca9685DriverImpl> {
  std::string name;
  Pca9685Settings settings;
  TransportOpener opener;
  std::vector<InitStep> init_steps;
  std::vector<unsigned> bindings;  // ChannelId -> chip channel
  chip::RegisterImage image;
  std::bitset<chip::kChannels> release_pending;  // released after their unsent pulse goes out

  asio::io_context* loop = nullptr;
  drivers::DriverEvents* events = nullptr;
  // Shared with the job on the worker, which is the only one to use it while `on_bus`.
  std::shared_ptr<I2cTransport> transport;
  std::optional<I2cWorker> worker;
  bool on_bus = false;  // the init or a transfer is on the worker; its report clears it
  // Held while on_bus: the loop has work outstanding (run() does not return, run_for() waits
  // for the report) though nothing of it is in the loop's own queues. Held and let go on the
  // loop's thread: a worker stuck past the loop's life never touches it.
  std::optional<asio::executor_work_guard<asio::io_context::executor_type>> bus_work;
  bool ready = false;   // init sequence done on the open transport
  bool flush_posted = false;
  bool stopped = false;
  // The daemon's log line names the device already ("device servos offline: ..."), so the
  // states say the chip: "pca9685 0x40 on /dev/i2c-1: ...".
  drivers::DeviceLifecycle life{chip_label(settings), settings.reconnect};
  drivers::Counters counts;

  Pca9685DriverImpl(std::string n, Pca9685Settings s, TransportOpener o)
      : name(std::move(n)), settings(std::move(s)), opener(std::move(o)) {
    init_steps = chip::init_sequence({settings.prescale, settings.totem_pole, settings.invert});
    if (!opener) {
      const auto bus = settings.bus;
      const auto address = settings.address;
      opener = [bus, address](std::string& why) -> std::unique_ptr<I2cTransport> { return I2cDev::open(bus, address, why); };
    }
  }

  std::string outputs_text() const {
    std::string out;
    for (auto c : settings.outputs) out += (out.empty() ? "" : ", ") + servo_channel_name(c);
    return out;
  }

  drivers::BindResult bind_output(std::string_view channel) {
    for (auto c : settings.outputs)
      if (servo_channel_name(c) == channel) {
        for (std::size_t i = 0; i < bindings.size(); ++i)
          if (bindings[i] == c) return static_cast<ChannelId>(i);
        bindings.push_back(c);
        return static_cast<ChannelId>(bindings.size() - 1);
      }
    return "device '" + name + "' (pca9685) has no output channel '" + std::string(channel) + "'; its outputs: " +
           outputs_text() + (settings.outputs.size() < chip::kChannels ? " (add it to `outputs:`)" : "");
  }

  double period() const { return chip::period_us(settings.prescale, settings.oscillator_hz); }

  void set_state(DeviceState s, const std::string& reason) { life.set_state(s, reason); }

  void open() {
    if (stopped) return;
    std::string why;
    transport = opener(why);
    if (!transport) {
      set_state(DeviceState::offline, why);
      schedule_retry();
      return;
    }
    ready = false;
    put_on_bus(true, [steps = init_steps](I2cTransport& t, std::string& why) { return run_steps(t, steps, why); });
  }

  // On the worker: the init sequence, its oscillator wait included.
  static bool run_steps(I2cTransport& t, const std::vector<InitStep>& steps, std::string& why) {
    for (const auto& step : steps) {
      if (step.kind == InitStep::Kind::wait) {
        std::this_thread::sleep_for(step.wait);
        continue;
      }
      const std::uint8_t v = step.value;
      if (!t.write(step.reg, std::span<const std::uint8_t>(&v, 1), why)) return false;
    }
    return true;
  }

  // On the worker: transfers in order, up to the first that fails.
  static bool run_transfers(I2cTransport& t, const std::vector<chip::Transfer>& transfers, std::string& why) {
    for (const auto& x : transfers)
      if (!t.write(x.reg, x.bytes, why)) return false;
    return true;
  }

  // Runs `work` (the init, or one transfer) on the worker with this device's transport; its
  // outcome comes back to bus_done() on the loop. Until then the device is on the bus, and the
  // work guard keeps the loop's run() from returning under it.
  using BusWork = std::function<bool(I2cTransport&, std::string& why)>;
  void put_on_bus(bool init, BusWork work) {
    on_bus = true;
    bus_work.emplace(loop->get_executor());
    worker->run([t = transport, work = std::move(work), init, w = weak_from_this()](const I2cWorker::Report& report) {
      std::string why;
      const bool ok = work(*t, why);
      report([w, ok, why, init] {
        if (auto self = w.lock()) self->bus_done(ok, why, init);
      });
    });
  }

  // The worker's report of the init (`init`) or of a transfer, back on the loop.
  void bus_done(bool ok, const std::string& why, bool init) {
    on_bus = false;
    bus_work.reset();
    if (stopped) return;  // stop() took over the bus
    if (!ok) return lost(why);
    if (init) return initialised();
    ++counts.writes_out;
    flush();  // what changed while the transfer was on the bus, and the releases it owed
  }

  void initialised() {
    ready = true;
    if (life.opened()) ++counts.reconnects;
    image.mark_known_changed();
    char text[96];
    std::snprintf(text, sizeof text, "online at %.6g Hz (prescale %u, period %.1f us)", 1e6 / period(), settings.prescale,
                  period());
    set_state(DeviceState::online, text);
    flush();
  }

  void schedule_retry() {
    life.retry_later(weak_from_this(), &Pca9685DriverImpl::open);
  }

  void lost(const std::string& why) {
    ++counts.errors;
    transport.reset();
    ready = false;
    set_state(DeviceState::offline, why);
    schedule_retry();
  }

  void request_flush() {
    if (flush_posted || !loop || stopped) return;
    flush_posted = true;
    asio::post(*loop, [w = weak_from_this()] {
      if (auto self = w.lock()) {
        self->flush_posted = false;
        self->flush();
      }
    });
  }

  // The changed channels, planned and taken out of the image's changed set; then the releases
  // that waited for that pulse are put into the image, for the transfer after it.
  std::optional<chip::Transfer> take_changes() {
    auto plan = chip::plan_update(image);
    if (!plan) return plan;
    image.clear_changed();
    for (unsigned c = 0; c < chip::kChannels; ++c)
      if (release_pending[c]) image.release(c);
    release_pending.reset();
    return plan;
  }

  // Sends what changed, in one transfer on the worker. While one is on the bus, changes stay
  // in the image (the latest value per channel) and go when it reports: a slow or hung bus
  // costs the loop nothing, and a needle skips to where it should be.
  void flush() {
    if (!ready || !transport || on_bus || stopped) return;  // kept in the image
    auto plan = take_changes();
    if (!plan) return;
    put_on_bus(false, [plan = std::move(*plan)](I2cTransport& t, std::string& why) {
      return t.write(plan.reg, plan.bytes, why);
    });
  }

  void write(ChannelId ch, double us) {
    if (ch >= bindings.size()) return;
    const auto off = chip::off_count(us, settings.prescale, settings.oscillator_hz);
    if (!off) {
      ++counts.errors;  // outside 0 <= pulse < period: the channel keeps its last pulse
      return;
    }
    image.drive(bindings[ch], *off);
    release_pending.reset(bindings[ch]);
    // Sent by flush(): one auto-increment transfer per change set.
  }

  // The daemon releases right after writing the park value, often in the same loop turn:
  // coalescing them would drop the park pulse, so a channel with an unsent pulse is released
  // by a second transfer after it.
  void release(ChannelId ch) {
    if (ch >= bindings.size()) return;
    const unsigned c = bindings[ch];
    if (image.changed()[c]) release_pending.set(c);
    else image.release(c);
    request_flush();
  }

  // The daemon has written the park values: they go after whatever is on the bus (the init
  // included: then every channel), then `on_stop: release`; stop() waits for them at most
  // kStopWait and says so when the bus did not take them.
  void stop() {
    if (stopped) return;
    stopped = true;  // what the worker reports from now on is dropped
    bus_work.reset();
    life.stop();
    std::string outcome = "stopped";
    if (transport && worker) {
      if (!ready) image.mark_known_changed();  // the init runs first on the worker
      std::vector<chip::Transfer> last;
      while (auto plan = take_changes()) last.push_back(std::move(*plan));  // the park values, then the releases they owed
      if (settings.on_stop == StopAction::release) {
        for (auto c : bindings) image.release(c);
        if (auto plan = take_changes()) last.push_back(std::move(*plan));
      }
      auto failed = std::make_shared<std::string>();
      worker->run([t = transport, last = std::move(last), failed](const I2cWorker::Report&) {
        std::string why;
        if (!run_transfers(*t, last, why)) *failed = why.empty() ? "write failed" : why;
      });
      if (!worker->wait_idle(kStopWait)) {
        ++counts.errors;
        outcome = "stopped; the bus did not take the park values within " +
                  std::to_string(kStopWait.count()) + " ms (a hung bus: check the wiring and the chip's power)";
      } else if (!failed->empty()) {  // read after wait_idle: the job has ended
        ++counts.errors;
        outcome = "stopped; the park values were not sent: " + *failed;
      }
    }
    transport.reset();
    ready = false;
    set_state(DeviceState::offline, outcome);
  }

  // The contract's calls (PimplDriver forwards them here).
  drivers::BindResult bind_input(std::string_view channel) {
    return "device '" + name + "' (pca9685) has no input channels (asked for '" + std::string(channel) +
           "'); its outputs: " + outputs_text();
  }

  // Joined the loop (PimplDriver::start): the worker posts its results to it, then the first open.
  void start() {
    worker.emplace([l = loop](std::function<void()> fn) { asio::post(*l, std::move(fn)); });
    open();
  }

  DeviceState state() const { return life.state(); }
  drivers::Counters counters() const { return counts; }

  drivers::ChannelTraits traits(std::string_view) const {
    // Every channel is a pulse in microseconds, at most 4095 of the period's 4096 counts.
    drivers::ChannelTraits t;
    const double us = period();
    t.min = 0;
    t.max = us * 4095 / 4096;  // 12-bit counts
    char note[160];
    std::snprintf(note, sizeof note, "a PCA9685 pulse is shorter than its period, %.0f us at %.4g Hz", us, 1e6 / us);
    t.range_note = note;
    return t;
  }

  std::vector<drivers::ChannelInfo> channels() const {
    std::vector<drivers::ChannelInfo> out;
    const double us = period();
    char detail[96];
    std::snprintf(detail, sizeof detail, "pulse 0..%.0f us (less than the period), %.2f us per count", us, us / 4096.0);
    for (auto c : settings.outputs) out.push_back({servo_channel_name(c), drivers::Direction::output, detail});
    return out;
  }
};

Pca9685Driver::Pca9685Driver(std::string name, Pca9685Settings settings, TransportOpener opener)
    : PimplDriver(std::make_shared<Pca9685DriverImpl>(std::move(name), std::move(settings), std::move(opener))) {}

bool Pca9685Driver::on_bus() const { return impl_->on_bus; }

std::unique_ptr<drivers::Driver> make_pca9685_driver(std::string name, const Pca9685Settings& settings) {
  return std::make_unique<Pca9685Driver>(std::move(name), settings);
}

}  // namespace pb::i2c

template class pb::drivers::PimplDriver<pb::i2c::Pca9685DriverImpl>;
