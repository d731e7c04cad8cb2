#pragma once
// The motion of one step/dir stepper (a gauge needle), planned one step at a time over an
// integer step position. Pure: the caller passes the time; a driver thread asks what to do
// next, does it, and says when it did.
//
// The speed model. The speed of a step is 1 / (time since the previous step). Between two
// consecutive steps of a move the square of the speed changes by at most 2 * accel (constant
// acceleration over one step of distance), and never exceeds max_speed. A move starts from
// rest at the floor speed v0 = min(sqrt(2 * accel), max_speed) and ends with a step no faster
// than v0, so it could have been the first of a move: the motor only stops, starts and reverses
// at v0 (never "at speed"). To stop at the target the planner caps the next step's squared
// speed at 2 * accel * (steps left): the trapezoid falls out of that cap.
//
// A new target mid-move re-plans from the current speed: further the same way, it goes on
// accelerating; nearer than the stopping distance, or behind, it decelerates as hard as it may,
// overshoots, stops at v0 and comes back.
//
// Backlash: on a change of direction `backlash` extra steps are taken first; they take up the
// gear slack and do not change the position (a reversal before all of it was taken up needs
// only the part already taken). They are part of the move's distance, so the ramp covers them.
//
// Homing: drive range + margin steps toward zero at home_speed (ramped like any move); the end
// stop holds the needle at zero, so afterwards position = 0 and the slack is taken up toward
// zero. Before homing, homed() is false. home() while moving first stops the move.
//
// Coils: a step needs them on (coils_on() turns true with the first step of a move). At rest
// they go off idle_off after the last step (never, without idle_off); release() turns them off
// as soon as the motor is at rest (at once when it is), and the next target turns them on again.
//
// Lifecycle for the driver thread:
//   n = next_step(now)   step: take a step in n.direction at n.when (>= now) and then call
//                        step_taken(actual time); wait: nothing to do before n.when (coils
//                        go off then: call again); rest: nothing to do until a new target.
//   next_step is idempotent: it may be called again (a new target arrived) without a step.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace pb {

struct StepperParams {
  double max_speed = 1000;   // steps/s
  double accel = 5000;       // steps/s^2
  int range = 945;           // steps: positions 0..range
  int backlash = 0;          // steps
  double home_speed = 300;   // steps/s, capped at max_speed
  int home_margin = 95;      // steps past range when homing
  std::optional<std::chrono::nanoseconds> idle_off;  // coils off this long after the last step
};

class StepperMotion {
 public:
  using Nanos = std::chrono::nanoseconds;
  enum class Kind : std::uint8_t { step, wait, rest };
  struct Next {
    Kind kind = Kind::rest;
    Nanos when{0};
    int direction = 0;  // step: +1 away from zero, -1 toward zero
  };

  static std::optional<std::string> validate(const StepperParams& p);
  explicit StepperMotion(StepperParams p);

  // The position is known (a remembered one, or 0 trusted): homed, at rest. `slack` is where
  // the gear sits in its backlash: 0 taken up toward zero (as after homing), backlash toward
  // the top.
  void set_position(int steps, int slack = 0);
  void home();
  // Clamped to 0..range. Kept during homing and applied after it.
  void set_target(int steps);
  void release();
  // The motor stopped without braking (its lines failed): at rest now, and the position is no
  // longer known (homed() false until home() or set_position()).
  void halt();

  Next next_step(Nanos now);
  void step_taken(Nanos at);

  int position() const { return position_; }
  int target() const { return target_; }
  bool homed() const { return homed_; }
  bool homing() const { return homing_left_ > 0 || home_pending_; }
  bool at_rest() const { return speed2_ == 0 && !homing() && position_ == target_; }
  int slack() const { return slack_; }
  bool coils_on() const { return coils_; }
  double speed() const;  // steps/s of the last step of a move, 0 at rest
  std::uint64_t steps_taken() const { return steps_; }
  const StepperParams& params() const { return p_; }

 private:
  struct Plan {
    Kind kind = Kind::rest;
    Nanos when{0};
    int direction = 0;
    double speed2 = 0;
  };
  Plan plan(Nanos now);
  Plan step_at(Nanos now, int direction, double speed2) const;
  Plan from_rest(Nanos now);
  int distance(int direction) const;
  double vmax() const;
  double floor2() const;

  StepperParams p_;
  int position_ = 0;
  int target_ = 0;
  bool homed_ = false;
  bool home_pending_ = false;
  int homing_left_ = 0;
  int direction_ = 0;  // of the current move, 0 at rest
  int slack_ = 0;      // 0..backlash: 0 = taken up toward zero, backlash = toward the top
  double speed2_ = 0;       // squared speed of the last step, 0 at rest
  std::optional<Nanos> last_step_;
  bool coils_ = false;
  bool released_ = false;
  Plan planned_;
  std::uint64_t steps_ = 0;
};

}  // namespace pb
