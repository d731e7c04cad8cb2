#include "io/stepper_motion.hpp"

#include <algorithm>
#include <cmath>

namespace pb {

namespace {

bool positive(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

std::optional<std::string> StepperMotion::validate(const StepperParams& p) {
  if (!positive(p.max_speed)) return "max_speed must be a positive number of steps/s";
  if (!positive(p.accel)) return "accel must be a positive number of steps/s^2";
  if (!positive(p.home_speed)) return "home_speed must be a positive number of steps/s";
  if (p.range < 1) return "range must be at least 1 step";
  if (p.backlash < 0) return "backlash must not be negative";
  if (p.home_margin < 0) return "home_margin must not be negative";
  if (p.idle_off && p.idle_off->count() < 0) return "idle_off must not be negative";
  return std::nullopt;
}

StepperMotion::StepperMotion(StepperParams p) : p_(std::move(p)) {}

void StepperMotion::set_position(int steps, int slack) {
  position_ = target_ = std::clamp(steps, 0, p_.range);
  slack_ = std::clamp(slack, 0, p_.backlash);
  homed_ = true;
  home_pending_ = false;
  homing_left_ = 0;
  speed2_ = 0;
  direction_ = 0;
  planned_ = {};
}

void StepperMotion::home() { home_pending_ = true; }

void StepperMotion::set_target(int steps) {
  target_ = std::clamp(steps, 0, p_.range);
  released_ = false;
}

void StepperMotion::release() { released_ = true; }

void StepperMotion::halt() {
  speed2_ = 0;
  direction_ = 0;
  homing_left_ = 0;
  home_pending_ = false;
  homed_ = false;
  planned_ = {};
}

double StepperMotion::speed() const { return std::sqrt(speed2_); }

double StepperMotion::vmax() const {
  return homing_left_ > 0 ? std::min(p_.home_speed, p_.max_speed) : p_.max_speed;
}

// The squared speed a move starts and ends at: one step of acceleration from rest.
double StepperMotion::floor2() const { return std::min(2 * p_.accel, vmax() * vmax()); }

// Steps still to go in `direction` (slack first), 0 when the target is not that way.
int StepperMotion::distance(int direction) const {
  if (homing_left_ > 0) return direction < 0 ? homing_left_ : 0;
  if (home_pending_) return 0;  // stop first
  const int ahead = (target_ - position_) * direction;
  if (ahead <= 0) return 0;
  return ahead + (direction > 0 ? p_.backlash - slack_ : slack_);
}

StepperMotion::Plan StepperMotion::step_at(Nanos now, int direction, double speed2) const {
  const Nanos interval{std::llround(1e9 / std::sqrt(speed2))};
  Plan p;
  p.kind = Kind::step;
  p.direction = direction;
  p.speed2 = speed2;
  p.when = last_step_ ? std::max(now, *last_step_ + interval) : now;
  return p;
}

StepperMotion::Plan StepperMotion::from_rest(Nanos now) {
  if (home_pending_) {
    home_pending_ = false;
    homing_left_ = p_.range + p_.home_margin;
    homed_ = false;
  }
  int direction = 0;
  if (homing_left_ > 0) direction = -1;
  else if (target_ != position_) direction = target_ > position_ ? 1 : -1;
  if (direction != 0) return step_at(now, direction, floor2());

  Plan p;  // nothing to move: the coils
  if (!coils_) return p;
  if (released_ || !p_.idle_off || !last_step_ || now >= *last_step_ + *p_.idle_off) {
    if (released_ || p_.idle_off) coils_ = false;
    return p;
  }
  p.kind = Kind::wait;
  p.when = *last_step_ + *p_.idle_off;
  return p;
}

StepperMotion::Plan StepperMotion::plan(Nanos now) {
  if (speed2_ == 0) return from_rest(now);
  const double a2 = 2 * p_.accel;
  const double f2 = floor2();
  const int d = direction_;
  const int left = distance(d);
  if (left >= 1 && speed2_ - a2 <= a2 * left * (1 + 1e-12)) {
    // Never below f2: each of the three bounds is at least 2 * accel or vmax^2.
    return step_at(now, d, std::min({speed2_ + a2, vmax() * vmax(), a2 * left}));
  }
  // Nothing ahead, or too close to stop: stop if slow enough, else brake as hard as allowed
  // (overshooting; the stop lies no further than the target the speed was planned for).
  if (speed2_ <= f2 * (1 + 1e-12)) {
    speed2_ = 0;
    direction_ = 0;
    return from_rest(now);
  }
  return step_at(now, d, std::max(f2, speed2_ - a2));
}

StepperMotion::Next StepperMotion::next_step(Nanos now) {
  planned_ = plan(now);
  return {planned_.kind, planned_.when, planned_.direction};
}

void StepperMotion::step_taken(Nanos at) {
  if (planned_.kind != Kind::step) return;
  const int d = planned_.direction;
  ++steps_;
  coils_ = true;
  last_step_ = at;
  speed2_ = planned_.speed2;
  direction_ = d;
  planned_ = {};
  if (homing_left_ > 0) {
    if (--homing_left_ == 0) {
      // Against the end stop: zero, with the slack taken up toward it.
      position_ = 0;
      slack_ = 0;
      homed_ = true;
    }
    return;
  }
  if (d > 0) {
    if (slack_ < p_.backlash) ++slack_;
    else ++position_;
  } else {
    if (slack_ > 0) --slack_;
    else --position_;
  }
}

}  // namespace pb
