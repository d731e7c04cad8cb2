#include "drivers/stepper/stepper_driver.hpp"

#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "config/yaml_reader.hpp"
#include "drivers/stepper/gpio_step_dir_pins.hpp"
#include "drivers/common/device_lifecycle.hpp"
#include "drivers/common/pimpl_driver_calls.hpp"

namespace pb::stepper {

namespace asio = boost::asio;
using drivers::ChannelId;
using drivers::DeviceState;
using Nanos = std::chrono::nanoseconds;
using namespace std::chrono_literals;

namespace {

class MonotonicStepClock final : public StepClock {
 public:
  Nanos now() override { return std::chrono::steady_clock::now().time_since_epoch(); }
  void sleep_until(Nanos t) override {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(t.count() / 1000000000);
    ts.tv_nsec = static_cast<long>(t.count() % 1000000000);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
  bool wait_until(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, Nanos t,
                  const std::function<bool()>& woken) override {
    const std::chrono::steady_clock::time_point until(std::chrono::duration_cast<std::chrono::steady_clock::duration>(t));
    return cv.wait_until(lock, until, woken);
  }
};

constexpr auto kStopSettle = 5s;  // how long stop() lets the park moves finish

}  // namespace

std::shared_ptr<StepClock> monotonic_step_clock() { return std::make_shared<MonotonicStepClock>(); }

struct StepperDriverImpl : std::enable_shared_from_this<StepperDriverImpl> {
  struct Motor {
    MotorSettings settings;
    StepperMotion motion;
    std::unique_ptr<StepDirPins> pins;
    bool enable_on = false;
    int dir = 0;        // last level set: +1 up, -1 down, 0 unknown
    bool lost = false;  // a line failed: steps may be lost, home again when the lines are back
    explicit Motor(const MotorSettings& s) : settings(s), motion(s.motion()) {}
  };

  std::string name;
  StepperSettings settings;
  std::shared_ptr<drivers::DriverMemory> memory;
  PinsOpener opener;
  std::shared_ptr<StepClock> clock;

  // Loop thread only.
  std::vector<std::optional<double>> staged;  // per motor: degrees written since the last flush()
  asio::io_context* loop = nullptr;
  drivers::DriverEvents* events = nullptr;
  bool started = false, stopped = false;

  // Shared with the worker.
  mutable std::mutex mutex;
  std::condition_variable wake;
  std::vector<Motor> motors;
  bool changed = false;  // a write or release the worker has not planned with yet
  bool stopping = false;
  bool opened_once = false;
  std::chrono::steady_clock::time_point stop_deadline;
  drivers::Counters counts;
  std::atomic<DeviceState> found_state{DeviceState::offline};  // what the worker last found
  drivers::DeviceLifecycle life;  // loop thread only: what is said
  std::thread worker;  // last: joined before the members it uses go

  StepperDriverImpl(std::string n, StepperSettings s, std::shared_ptr<drivers::DriverMemory> m, PinsOpener o,
       std::shared_ptr<StepClock> c)
      : name(std::move(n)),
        settings(std::move(s)),
        memory(std::move(m)),
        opener(std::move(o)),
        clock(std::move(c)),
        life("device '" + name + "'", settings.reconnect) {
    for (const auto& ms : settings.motors) motors.emplace_back(ms);
    if (!opener) opener = gpio_pins_opener(settings.chip, name);
    if (!clock) clock = monotonic_step_clock();
  }

  std::string key(const Motor& m) const { return name + "/" + m.settings.name; }

  std::string motor_names() const {
    std::string out;
    for (const auto& m : settings.motors) out += (out.empty() ? "" : ", ") + m.name;
    return out;
  }

  // From either thread; what is said is decided on the loop thread (DeviceLifecycle's rule).
  void set_state(DeviceState s, const std::string& reason) {
    found_state.store(s);
    if (!loop) return;
    asio::post(*loop, [w = weak_from_this(), s, reason] {
      if (auto self = w.lock()) self->life.set_state(s, reason);
    });
  }

  // --- worker thread, holding `lock` except while sleeping ---

  void close_pins() {
    for (auto& m : motors) {
      if (m.pins && m.enable_on) {
        try {
          m.pins->set_enable(false);
        } catch (const std::exception&) {
          // The line is gone with its chip: the coils are unpowered anyway.
        }
      }
      m.pins.reset();
      m.enable_on = false;
      m.dir = 0;
    }
  }

  bool open_pins() {
    for (auto& m : motors) {
      if (m.pins) continue;
      try {
        m.pins = opener(m.settings);
        m.pins->set_enable(false);
      } catch (const std::exception& e) {
        m.pins.reset();
        ++counts.errors;
        set_state(DeviceState::offline, "motor '" + m.settings.name + "': " + e.what());
        return false;
      }
      if (m.lost) {
        m.lost = false;
        if (m.settings.home == HomeMode::at_start) m.motion.home();
      }
    }
    if (opened_once) ++counts.reconnects;
    opened_once = true;
    set_state(DeviceState::online, "lines open on " + settings.chip);
    return true;
  }

  bool step(Motor& m, const StepperMotion::Next& n) {
    Nanos at{};
    try {
      if (!m.enable_on) {
        m.pins->set_enable(true);
        m.enable_on = true;
      }
      if (m.dir != n.direction) {
        m.pins->set_dir(n.direction > 0);
        m.dir = n.direction;
      }
      at = clock->now();  // the interval to the next step counts from the edge itself
      m.pins->step_pulse();
    } catch (const std::exception& e) {
      ++counts.errors;
      for (auto& other : motors) {
        if (!other.motion.at_rest() || &other == &m) {
          other.motion.halt();
          other.lost = true;
        }
      }
      close_pins();
      set_state(DeviceState::offline, "motor '" + m.settings.name + "': " + e.what());
      return false;
    }
    m.motion.step_taken(at);
    return true;
  }

  bool all_at_rest() const {
    return std::all_of(motors.begin(), motors.end(), [](const Motor& m) { return m.motion.at_rest(); });
  }

  // Drives the motors until stop() (true) or a line fails (false).
  bool drive(std::unique_lock<std::mutex>& lock) {
    for (;;) {
      if (stopping && (all_at_rest() || std::chrono::steady_clock::now() >= stop_deadline)) return true;
      changed = false;
      const Nanos now = clock->now();
      std::optional<Nanos> next_step, next_wait;
      bool stepped = false;
      for (auto& m : motors) {
        const auto n = m.motion.next_step(now);
        if (n.kind == StepperMotion::Kind::step) {
          if (n.when <= now) {
            if (!step(m, n)) return false;
            stepped = true;
          } else {
            next_step = std::min(next_step.value_or(n.when), n.when);
          }
        } else if (n.kind == StepperMotion::Kind::wait) {
          next_wait = std::min(next_wait.value_or(n.when), n.when);
        }
        if (!m.motion.coils_on() && m.enable_on) {
          try {
            m.pins->set_enable(false);  // idle_off or release
            m.enable_on = false;
          } catch (const std::exception& e) {
            ++counts.errors;
            m.lost = true;
            close_pins();
            set_state(DeviceState::offline, "motor '" + m.settings.name + "': " + e.what());
            return false;
          }
        }
      }
      if (stepped) continue;
      if (next_step && (!next_wait || *next_step <= *next_wait)) {
        // Step timing: an absolute deadline on CLOCK_MONOTONIC. A write arriving meanwhile is
        // planned with right after (a step interval is at most 1 / v0).
        lock.unlock();
        clock->sleep_until(*next_step);
        lock.lock();
      } else if (next_wait) {
        clock->wait_until(lock, wake, *next_wait, [this] { return changed || stopping; });
      } else {
        wake.wait(lock, [this] { return changed || stopping; });
      }
    }
  }

  void run() {
    // The default 50 us timer slack would be added to every step interval (each counts from the
    // real edge), costing a tenth of the top speed; 1 ns asks for the timer's own precision.
    prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
    std::unique_lock lock(mutex);
    // The lines are reopened on this thread (a GPIO chip's open can block), with the backoff
    // every family uses (reconnect: first_ms doubling to max_ms).
    pb::Backoff backoff(settings.reconnect.first, settings.reconnect.max);
    for (;;) {
      if (!open_pins()) {
        if (wake.wait_for(lock, backoff.next(), [this] { return stopping; })) break;
        continue;
      }
      backoff.reset();
      if (drive(lock) || stopping) break;
      // A line failed: give the chip time to come back before reopening.
      if (wake.wait_for(lock, backoff.next(), [this] { return stopping; })) break;
    }
    close_pins();
  }

  // --- loop thread ---

  void start_motion() {
    for (auto& m : motors) {
      const auto remembered = memory ? memory->get(key(m)) : std::nullopt;
      if (remembered) {
        const auto slack = memory->get(key(m) + "/slack");
        m.motion.set_position(static_cast<int>(std::lround(*remembered)),
                              slack ? static_cast<int>(std::lround(*slack)) : 0);
      } else if (m.settings.home == HomeMode::at_start) {
        m.motion.home();
      } else {
        m.motion.set_position(0);
      }
    }
  }

  void shutdown(std::chrono::steady_clock::duration settle) {
    {
      std::lock_guard g(mutex);
      stopping = true;
      stop_deadline = std::chrono::steady_clock::now() + settle;
    }
    wake.notify_all();
    if (worker.joinable()) worker.join();
  }

  void remember() {
    if (!memory) return;
    for (const auto& m : motors) {
      // Only a position that is exact: homed (or remembered) and not cut off mid-move.
      if (m.motion.homed() && m.motion.at_rest() && !m.lost) {
        memory->put(key(m), m.motion.position());
        memory->put(key(m) + "/slack", m.motion.slack());
      } else {
        memory->forget(key(m));
        memory->forget(key(m) + "/slack");
      }
    }
  }

  // The driver is destroyed without stop(): halt at once and remember nothing (the positions
  // are not known to be exact).
  void abandon() {
    events = nullptr;
    life.detach();
    shutdown(0s);
  }

  // The contract's calls (PimplDriver forwards them here).
  drivers::BindResult bind_input(std::string_view channel) {
    return "device '" + name + "' (stepper) has no input '" + std::string(channel) +
           "': its channels are outputs, one per motor: " + motor_names();
  }

  drivers::BindResult bind_output(std::string_view channel) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < settings.motors.size(); ++i) {
      if (settings.motors[i].name == channel) return static_cast<ChannelId>(i);
      names.push_back(settings.motors[i].name);
    }
    return "device '" + name + "' (stepper): no motor named '" + std::string(channel) + "'" +
           config::did_you_mean(channel, names) + "; motors: " + motor_names();
  }

  void start(asio::io_context& l, drivers::DriverEvents& e) {
    if (started) return;
    started = true;
    loop = &l;
    events = &e;
    life.start(l, &e);
    start_motion();
    worker = std::thread([impl = this] { impl->run(); });
  }

  void write(ChannelId channel, double degrees) {
    if (channel >= motors.size() || !std::isfinite(degrees)) {
      std::lock_guard g(mutex);
      ++counts.errors;
      return;
    }
    // Staged on the loop thread; flush() hands the change set to the worker at once.
    staged.resize(motors.size());
    staged[channel] = degrees;
  }

  void flush() {
    if (staged.empty()) return;
    {
      std::lock_guard g(mutex);
      for (std::size_t c = 0; c < staged.size(); ++c) {
        if (!staged[c]) continue;
        auto& m = motors[c];
        m.motion.set_target(m.settings.to_steps(*staged[c]));
        ++counts.writes_out;
      }
      changed = true;
    }
    staged.clear();
    wake.notify_all();
  }

  void release(ChannelId channel) {
    std::lock_guard g(mutex);
    if (channel >= motors.size()) return;
    motors[channel].motion.release();
    changed = true;
    wake.notify_all();
  }

  bool set_zero(ChannelId channel) {
    std::lock_guard g(mutex);
    if (channel >= motors.size()) return false;
    auto& m = motors[channel];
    // Where the gear sits in its backlash stays as it is: only the count is renamed.
    const int slack = m.motion.slack();
    m.motion.set_position(0, slack);
    if (memory) {
      memory->put(key(m), 0);
      memory->put(key(m) + "/slack", slack);
    }
    changed = true;
    wake.notify_all();
    return true;
  }

  void stop() {
    if (!started || stopped) return;
    flush();  // the park values the daemon wrote last
    stopped = true;
    shutdown(kStopSettle);
    remember();
    found_state.store(DeviceState::offline);
    life.stop();
    life.set_state(DeviceState::offline, "stopped");
    life.detach();
    events = nullptr;
  }

  DeviceState state() const { return found_state.load(); }

  drivers::Counters counters() const {
    std::lock_guard g(mutex);
    return counts;
  }

  drivers::ChannelTraits traits(std::string_view channel) const {
    drivers::ChannelTraits t;
    for (const auto& m : settings.motors)
      if (m.name == channel) {
        t.min = 0;
        t.max = m.range;
        char note[96];
        std::snprintf(note, sizeof note, "motor %s turns 0 to %g degrees (its range)", m.name.c_str(), m.range);
        t.range_note = note;
      }
    return t;
  }

  std::vector<drivers::ChannelInfo> channels() const {
    std::vector<drivers::ChannelInfo> out;
    for (const auto& m : settings.motors) {
      auto num = [](double v) {
        std::string s = std::to_string(v);
        s.erase(s.find_last_not_of('0') + 1);
        if (s.back() == '.') s.pop_back();
        return s;
      };
      out.push_back({m.name, drivers::Direction::output,
                     "degrees 0.." + num(m.range) + " (" + std::to_string(m.range_steps()) + " steps), step " + m.step +
                         " dir " + m.dir + (m.enable ? " enable " + *m.enable : std::string())});
    }
    return out;
  }
};

StepperDriver::StepperDriver(std::string name, StepperSettings settings, std::shared_ptr<drivers::DriverMemory> memory,
                             PinsOpener opener, std::shared_ptr<StepClock> clock)
    : PimplDriver(std::make_shared<StepperDriverImpl>(std::move(name), std::move(settings), std::move(memory),
                                                      std::move(opener), std::move(clock))) {}

std::optional<MotorStatus> StepperDriver::status(std::string_view motor) const {
  std::lock_guard g(impl_->mutex);
  for (const auto& m : impl_->motors) {
    if (m.settings.name != motor) continue;
    MotorStatus s;
    s.position = m.motion.position();
    s.target = m.motion.target();
    s.homed = m.motion.homed();
    s.at_rest = m.motion.at_rest();
    s.coils_on = m.enable_on;
    s.steps = m.motion.steps_taken();
    return s;
  }
  return std::nullopt;
}

std::unique_ptr<drivers::Driver> make_stepper_driver(std::string name, const StepperSettings& settings,
                                                     std::shared_ptr<drivers::DriverMemory> memory) {
  return std::make_unique<StepperDriver>(std::move(name), settings, std::move(memory));
}

}  // namespace pb::stepper

template class pb::drivers::PimplDriver<pb::stepper::StepperDriverImpl>;
