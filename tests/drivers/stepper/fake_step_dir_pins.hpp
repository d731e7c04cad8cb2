#pragma once
// Stands in for the GPIO lines (no GPIO chip here): counts the steps each way and keeps the
// dir and enable levels, readable from the test thread while the driver's worker steps. With a
// FakeStepClock on the bench, the pulse and enable times are the fake clock's (the schedule the
// driver keeps); without, steady_clock's.
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/stepper/step_clock.hpp"
#include "drivers/stepper/step_dir_pins.hpp"

namespace pb::stepper {

struct FakeMotorLines {
  std::atomic<long> up{0}, down{0};     // steps taken each way
  std::atomic<long> net{0};             // up - down
  std::atomic<bool> dir_up{false};
  std::atomic<bool> enabled{false};
  std::atomic<long> steps_while_disabled{0};
  std::atomic<bool> fail_next_step{false};  // the next step_pulse throws (chip removed)
  std::mutex times_mutex;
  std::vector<std::chrono::nanoseconds> times;                        // of each pulse
  std::vector<std::pair<std::chrono::nanoseconds, bool>> enable_changes;  // when, on (under times_mutex)
};

// Time stands still until the driver sleeps or waits, then jumps to the deadline (plus
// `late(deadline)` for a sleep: a worker woken late). Thread-safe; `late` is set before start.
class FakeStepClock final : public StepClock {
 public:
  explicit FakeStepClock(Nanos start = std::chrono::seconds(100)) : t_(start.count()) {}
  Nanos now() override { return Nanos(t_.load()); }
  void sleep_until(Nanos t) override { advance_to(t + (late ? late(t) : Nanos(0))); }
  bool wait_until(std::unique_lock<std::mutex>&, std::condition_variable&, Nanos t,
                  const std::function<bool()>& woken) override {
    if (woken()) return true;
    advance_to(t);
    return woken();
  }
  std::function<Nanos(Nanos)> late;

 private:
  void advance_to(Nanos t) {
    auto cur = t_.load();
    while (cur < t.count() && !t_.compare_exchange_weak(cur, t.count())) {
    }
  }
  std::atomic<Nanos::rep> t_;
};

class FakeStepDirPins final : public StepDirPins {
 public:
  FakeStepDirPins(std::shared_ptr<FakeMotorLines> l, std::shared_ptr<StepClock> clock)
      : l_(std::move(l)), clock_(std::move(clock)) {}
  void set_dir(bool up) override { l_->dir_up = up; }
  void step_pulse() override {
    if (l_->fail_next_step.exchange(false)) throw std::runtime_error("fake: line gone");
    if (!l_->enabled) ++l_->steps_while_disabled;
    {
      std::lock_guard g(l_->times_mutex);
      l_->times.push_back(now());
    }
    if (l_->dir_up) {
      ++l_->up;
      ++l_->net;
    } else {
      ++l_->down;
      --l_->net;
    }
  }
  void set_enable(bool on) override {
    {
      std::lock_guard g(l_->times_mutex);
      l_->enable_changes.emplace_back(now(), on);
    }
    l_->enabled = on;
  }

 private:
  std::chrono::nanoseconds now() const {
    return clock_ ? clock_->now() : std::chrono::steady_clock::now().time_since_epoch();
  }
  std::shared_ptr<FakeMotorLines> l_;
  std::shared_ptr<StepClock> clock_;
};

// One FakeMotorLines per motor name, kept across openers (and driver instances).
struct FakeBench {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<FakeMotorLines>> motors;
  std::atomic<int> opens{0};
  std::atomic<int> fail_opens{0};  // this many opens throw first
  std::shared_ptr<StepClock> clock;  // the times the pins record (empty: steady_clock)

  std::shared_ptr<FakeMotorLines> lines(const std::string& motor) {
    std::lock_guard g(mutex);
    auto& p = motors[motor];
    if (!p) p = std::make_shared<FakeMotorLines>();
    return p;
  }
  PinsOpener opener() {
    return [this](const MotorSettings& m) -> std::unique_ptr<StepDirPins> {
      if (fail_opens > 0) {
        --fail_opens;
        throw std::runtime_error("fake: chip gpiochip9 not found");
      }
      ++opens;
      return std::make_unique<FakeStepDirPins>(lines(m.name), clock);
    };
  }
};

}  // namespace pb::stepper
