#pragma once
// Stands in for the GPIO lines (no GPIO chip here): counts the steps each way and keeps the
// dir and enable levels, readable from the test thread while the driver's worker steps.
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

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
  std::vector<std::chrono::steady_clock::time_point> times;  // of each pulse
};

class FakeStepDirPins final : public StepDirPins {
 public:
  explicit FakeStepDirPins(std::shared_ptr<FakeMotorLines> l) : l_(std::move(l)) {}
  void set_dir(bool up) override { l_->dir_up = up; }
  void step_pulse() override {
    if (l_->fail_next_step.exchange(false)) throw std::runtime_error("fake: line gone");
    if (!l_->enabled) ++l_->steps_while_disabled;
    {
      std::lock_guard g(l_->times_mutex);
      l_->times.push_back(std::chrono::steady_clock::now());
    }
    if (l_->dir_up) {
      ++l_->up;
      ++l_->net;
    } else {
      ++l_->down;
      --l_->net;
    }
  }
  void set_enable(bool on) override { l_->enabled = on; }

 private:
  std::shared_ptr<FakeMotorLines> l_;
};

// One FakeMotorLines per motor name, kept across openers (and driver instances).
struct FakeBench {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<FakeMotorLines>> motors;
  std::atomic<int> opens{0};
  std::atomic<int> fail_opens{0};  // this many opens throw first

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
      return std::make_unique<FakeStepDirPins>(lines(m.name));
    };
  }
};

}  // namespace pb::stepper
