#include "drivers/stepper/gpio_step_dir_pins.hpp"

#include <time.h>

#include <memory>

#include "drivers/gpio/gpio_chip.hpp"

namespace pb::stepper {

namespace {

// The VID6606 wants its step pulse at least 1 us wide and dir set up before the edge; a libgpiod
// set_value is one ioctl (a few us on a Raspberry Pi), so waiting on the clock guarantees the
// minimum even on a fast machine without adding much.
constexpr long kMinPulseNs = 1000;

void hold_at_least(long ns) {
  timespec start{}, now{};
  clock_gettime(CLOCK_MONOTONIC, &start);
  do {
    clock_gettime(CLOCK_MONOTONIC, &now);
  } while ((now.tv_sec - start.tv_sec) * 1000000000L + (now.tv_nsec - start.tv_nsec) < ns);
}

class GpioStepDirPins final : public StepDirPins {
 public:
  GpioStepDirPins(const gpio::GpioChip& chip, const MotorSettings& m, const std::string& consumer) {
    std::vector<gpio::OutputLine> lines = {{m.step, false, false}, {m.dir, m.reverse, false}};
    if (m.enable) lines.push_back({*m.enable, m.enable_active_low, false});
    has_enable_ = m.enable.has_value();
    lines_ = gpio::OutputLines::request(chip, lines, consumer);
    levels_.assign(lines.size(), false);
  }
  ~GpioStepDirPins() override {
    try {
      if (has_enable_) set(kEnable, false);
      lines_.release();
    } catch (...) {
      // The chip is gone: nothing left to switch off.
    }
  }

  void set_dir(bool up) override {
    if (dir_known_ && levels_[kDir] == up) return;
    set(kDir, up);
    dir_known_ = true;
    hold_at_least(kMinPulseNs);  // dir setup time before the step edge
  }
  void step_pulse() override {
    set(kStep, true);
    hold_at_least(kMinPulseNs);
    set(kStep, false);
  }
  void set_enable(bool on) override {
    if (has_enable_) set(kEnable, on);
  }

 private:
  static constexpr std::size_t kStep = 0, kDir = 1, kEnable = 2;
  // Every change writes all three levels at once (one ioctl): a libgpiod v1 request is one
  // handle whose "set values" takes every line of the request, so the levels kept here are the
  // whole truth and a step pulse can never disturb dir or enable.
  void set(std::size_t index, bool on) {
    levels_[index] = on;
    lines_.set_values(levels_);
  }

  gpio::OutputLines lines_;
  std::vector<bool> levels_;
  bool has_enable_ = false;
  bool dir_known_ = false;
};

}  // namespace

PinsOpener gpio_pins_opener(std::string chip, std::string device) {
  auto opened = std::make_shared<gpio::GpioChip>();
  return [chip = std::move(chip), device = std::move(device), opened](const MotorSettings& m) -> std::unique_ptr<StepDirPins> {
    // Reopened after a failure (the chip may have come back as a new device).
    if (!*opened || !opened->present()) *opened = gpio::GpioChip::open(chip);
    return std::make_unique<GpioStepDirPins>(*opened, m, "panelbridge:" + device + "/" + m.name);
  };
}

}  // namespace pb::stepper
