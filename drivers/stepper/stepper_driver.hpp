#pragma once
// Gauge steppers on step/dir drivers: one output channel per motor (its name), taking degrees
// 0..range. A worker thread per device emits the steps on time (clock_nanosleep on
// CLOCK_MONOTONIC, absolute deadlines); the loop thread only hands it targets.
//
// Lifecycle and threads:
//   start()    reads the remembered positions (DriverMemory, key "<device>/<motor>"): a motor
//              with one is not homed; without one, `home: at-start` drives it against the
//              zero stop first and `home: never` trusts it is at 0. Then starts the worker,
//              which opens the lines (on failure: offline, retried with backoff 0.25..5 s).
//   write()    stages the latest target per motor; flush() (the daemon calls it once per loop
//              turn) hands the change set to the worker under one lock, so motors written
//              together start together; the worker re-plans at its next step (within one step
//              interval) or at once when at rest. Targets written while the lines are gone are
//              kept (the latest) and driven once they are back (after homing if steps were lost).
//   release()  coils off (enable inactive) as soon as the motor is at rest; position kept.
//   set_zero() the step position where the motor is becomes 0 (the needle does not move; a
//              move under way stops where it is), the target too; remembered at once
//              (DriverMemory), so a reload keeps it, a restart homes against the stop again.
//   stop()     lets the motors finish their moves (up to 5 s, the park values were written just
//              before), stops and joins the worker, turns the coils off, then remembers the
//              exact step position of every motor that is homed and at rest; a motor stopped
//              mid-move or mid-homing is forgotten, so its successor homes it.
// States: offline (lines not open, or a line failed: that motor is homed again once the
// lines are back, since steps may have been lost), online. Events are delivered on the loop.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "drivers/common/pimpl_driver.hpp"
#include "drivers/stepper/step_clock.hpp"
#include "drivers/stepper/step_dir_pins.hpp"
#include "drivers/stepper/stepper_settings.hpp"

namespace pb::stepper {

struct MotorStatus {
  int position = 0;  // steps
  int target = 0;    // steps
  bool homed = false;
  bool at_rest = true;
  bool coils_on = false;
  std::uint64_t steps = 0;  // steps emitted since start, homing included
};

// The driver's state, shared with the loop handlers it posts (stepper_driver.cpp).
struct StepperDriverImpl;

class StepperDriver final : public drivers::PimplDriver<StepperDriverImpl> {
 public:
  // `opener` empty: GPIO lines on settings.chip; `clock` empty: CLOCK_MONOTONIC (tests pass
  // a fake to check the planned step times). write() takes degrees.
  StepperDriver(std::string name, StepperSettings settings, std::shared_ptr<drivers::DriverMemory> memory,
                PinsOpener opener = {}, std::shared_ptr<StepClock> clock = {});

  // For `monitor` and tests; nullopt for an unknown motor.
  std::optional<MotorStatus> status(std::string_view motor) const;
};

std::unique_ptr<drivers::Driver> make_stepper_driver(std::string name, const StepperSettings& settings,
                                                     std::shared_ptr<drivers::DriverMemory> memory);

}  // namespace pb::stepper
