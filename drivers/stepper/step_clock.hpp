#pragma once
// The stepper worker's time: what time it is and the two ways it waits (for a step's deadline,
// for a coil timeout or a new target). The real clock is CLOCK_MONOTONIC with absolute
// deadlines; tests pass a fake that jumps to each deadline, so they check the schedule the
// driver plans and keeps instead of measuring wall-clock time on a busy machine.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>

namespace pb::stepper {

class StepClock {
 public:
  using Nanos = std::chrono::nanoseconds;  // since the clock's epoch
  virtual ~StepClock() = default;
  virtual Nanos now() = 0;
  // Until `t` (called without the driver's lock).
  virtual void sleep_until(Nanos t) = 0;
  // With `lock` held on entry and on return: until `t` or until `woken()` (checked under the
  // lock, after each notification of `cv`). Returns woken().
  virtual bool wait_until(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, Nanos t,
                          const std::function<bool()>& woken) = 0;
};

// CLOCK_MONOTONIC: steady_clock (libstdc++ on Linux), the clock the condition variable waits on
// and clock_nanosleep sleeps on.
std::shared_ptr<StepClock> monotonic_step_clock();

}  // namespace pb::stepper
