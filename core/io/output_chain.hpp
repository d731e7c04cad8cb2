#pragma once
// From a block value (an angle, an offset, a visibility 0/1, or a dataref) to device units
// (servo microseconds, stepper steps, PWM counts, a lamp level).
//
// The chain, in this order:
//   set_target(v) --deadband--> target --slew--> position --calibrate--> --limits--> device
// with `target` and `position` in `from` units (the block value's units) and the device value
// in device units.
//
// Parameters (YAML key = field name):
//   slew      `from` units per second, default 0 (none: position jumps to target). The
//             position never moves faster than this, whatever the targets or tick rate.
//   deadband  `from` units, default 0: a new target closer than this to the last accepted
//             target is ignored (servo jitter at rest). park() and unpark() bypass it.
//   calibrate table [[from, device], ...], default none (identity): gauge faces are not linear.
//   limits    [lo, hi] in device units, default none: the device value is clamped into it,
//             NEVER outside, whatever the table or target (clamps are counted).
//   park      in `from` units (so it goes through calibrate and limits like any value, and is
//             written in the gauge's own terms: "airspeed needle rests at 0"), default none.
//
// States:
//   unknown   no set_position() and no target yet (and no park value): nothing is written.
//   tracking  position slews toward the latest target.
//   parked    park(t): position slews toward the park value (or holds where it is when there
//             is no park value: an output with no park is never moved to a number nobody
//             measured); set_target() keeps recording the latest target without moving (and
//             without the deadband: the first target after a park is taken as it is, so no
//             value from before the outage survives it); unpark() slews back to the target.
//             Used while a value the output reads is unknown or stale, on stop, on fault.
//   held      hold(t): like parked, but it stays where it is whatever the park value
//             (`on_stale: hold`).
// A chain that is parked or held before it ever had a position (no park value) writes
// nothing; unpark() then puts it at its target at once (there is nothing to slew from).
// Construction with a park value starts with position = park: the chain assumes the device
// rests where the last stop left it. After reload/reconnect the runtime calls set_position()
// (or set_device_position() when the driver reports device units) so the device never jumps;
// set_position() also makes the next advance() write the device value of that position (the
// device may have lost its command while disconnected).
// A device value the calibration cannot reach (beyond the ends of its table: the web
// console's test mode drives a servo past a guessed table, or a reload brings a narrower
// one) is not jumped from either: the position goes to the nearest end of the table and the
// rest of the way (device units) is taken back first, at max_device_rate(), before the
// position slews on. So the device moves at most max_device_rate() all along.
//
// Driving it: the runtime calls advance(t) after every set_target()/park()/unpark() and from a
// timer while settling(); advance() returns the device value to write when it changed.
// Time t is monotonic seconds; a t earlier than the last is taken as no time passed.
// Non-finite targets are ignored (counted). No allocation after construction.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "io/piecewise_linear.hpp"

namespace pb {

struct OutputParams {
  double slew = 0.0;
  double deadband = 0.0;
  PiecewiseLinear calibrate;
  std::optional<std::array<double, 2>> limits;
  std::optional<double> park;
};

class OutputChain {
 public:
  static std::optional<std::string> validate(const OutputParams& p);
  explicit OutputChain(OutputParams p);

  void set_target(double v, double t);
  void park(double t);
  void hold(double t);
  void unpark(double t);
  bool parked() const { return rest_ != Rest::tracking; }  // parked or held
  bool held() const { return rest_ == Rest::held; }
  // Puts the position at its goal at once (a stop budget ran out).
  void arrive(double t);

  // Where the device is now, in `from` units: the chain slews from here; nothing is written.
  void set_position(double from_units);
  // The same in device units (through the inverse of calibrate, clamped to its table; what
  // the table cannot reach is slewed back in device units, see above). False when calibrate
  // is not invertible (then nothing changes).
  bool set_device_position(double device_units);
  // The device was driven from outside the chain and is at `device_units` now: as
  // set_device_position() where calibrate is invertible, else the position stays where it is
  // and the difference is slewed back in device units. Nothing when no position is known.
  void resume_from_device(double device_units);

  // Moves the position on to time t; returns the device value to write when it differs from
  // the last one returned (always, the first time a position is known).
  std::optional<double> advance(double t);
  bool settling() const;

  // The common output's whole step (issue 28): for a chain that tracks_directly() (tracking, a
  // known position, no slew, nothing to take back), track(v, t) is set_target(v, t) then
  // advance(t), the same state and the same result, without the slew's arithmetic between.
  bool tracks_directly() const { return rest_ == Rest::tracking && known_ && excess_ == 0 && p_.slew <= 0; }
  std::optional<double> track(double v, double t);

  double target() const { return goal(); }  // where the position is heading (from units)
  double position() const { return position_; }  // in from units
  double device_value() const { return device_; }  // device units, after limits
  // Device units still to take back before the position moves (see set_device_position()).
  double device_excess() const { return excess_; }
  bool position_known() const { return known_; }

  // For the recording and its checker: the park value in device units (none without one), and
  // the fastest the device value may change, in device units per second (slew times the
  // steepest segment of calibrate; none without a slew).
  std::optional<double> park_device_value() const;
  std::optional<double> max_device_rate() const;

  std::uint64_t clamp_count() const { return clamps_; }
  std::uint64_t rejected_targets() const { return rejected_; }

 private:
  enum class Rest : std::uint8_t { tracking, parked, held };
  void rest(Rest how, double t);
  double park_target() const;
  double goal() const;  // where the position is heading now
  [[gnu::always_inline]] double to_device(double from_units);  // per write: inlined
  void move_to(double t);
  void take_back(double device_units);  // the excess of `device_units` over the position's value
  void note_time(double t);              // t, when finite, is the latest time seen
  // advance()'s end: the device value when it changed (inlined: per write)
  [[gnu::always_inline]] std::optional<double> write_position();

  OutputParams p_;
  std::optional<PiecewiseLinear> inverse_;
  double target_ = 0.0;       // latest accepted target (from units)
  double hold_ = 0.0;         // where it rests when held, or parked with no park value
  double position_ = 0.0;     // from units
  double device_ = 0.0;       // device value of position_ (after limits)
  double written_ = 0.0;      // last device value returned by advance()
  double excess_ = 0.0;       // device units beyond the position's value, taken back first
  std::optional<double> device_rate_;  // max_device_rate(), once
  double last_t_ = 0.0;
  bool time_known_ = false;
  bool known_ = false;        // position known
  bool has_target_ = false;
  bool ever_written_ = false;
  Rest rest_ = Rest::tracking;
  bool last_clamped_ = false;  // to_device() had to clamp
  std::uint64_t clamps_ = 0;
  std::uint64_t rejected_ = 0;
};

// Inline: the per-sample steps (a target, a move, a device value) are on every output's write
// (issue 28: a call less each on the path).
inline double OutputChain::park_target() const { return p_.park && rest_ == Rest::parked ? *p_.park : hold_; }

inline double OutputChain::goal() const {
  if (rest_ != Rest::tracking) return park_target();
  return has_target_ ? target_ : position_;
}

inline double OutputChain::to_device(double from_units) {
  double d = p_.calibrate.eval(from_units);
  last_clamped_ = false;
  if (p_.limits) {
    const double c = std::clamp(d, (*p_.limits)[0], (*p_.limits)[1]);
    last_clamped_ = c != d;
    d = c;
  }
  return d;
}

inline void OutputChain::note_time(double t) {
  if (!std::isfinite(t)) return;
  last_t_ = time_known_ ? std::max(last_t_, t) : t;
  time_known_ = true;
}

inline void OutputChain::move_to(double t) {
  double dt = 0;
  if (std::isfinite(t) && time_known_) dt = std::max(0.0, t - last_t_);
  note_time(t);
  if (!known_) return;
  if (excess_ != 0) {
    // First the way the table cannot express, at the device rate; what is left of dt moves
    // the position (so the device never moves faster than max_device_rate()).
    const double step = *device_rate_ * dt;
    if (std::fabs(excess_) > step) {
      excess_ -= std::copysign(step, excess_);
      return;
    }
    dt -= std::fabs(excess_) / *device_rate_;
    excess_ = 0;
  }
  const double g = goal();
  if (p_.slew <= 0) {
    position_ = g;
    return;
  }
  const double max_step = p_.slew * dt;
  const double d = g - position_;
  if (std::fabs(d) <= max_step) position_ = g;
  else position_ += d > 0 ? max_step : -max_step;
}

inline void OutputChain::set_target(double v, double t) {
  if (!std::isfinite(v)) {
    ++rejected_;
    return;
  }
  move_to(t);  // the slew so far ran toward the old target
  // The deadband keeps a tracking needle still; a resting one only records where to go.
  if (rest_ == Rest::tracking && has_target_ && std::fabs(v - target_) < p_.deadband) return;
  target_ = v;
  has_target_ = true;
  if (!known_ && rest_ == Rest::tracking) {
    // Nothing to slew from: the first target is where the device goes.
    position_ = v;
    known_ = true;
  }
}

inline bool OutputChain::settling() const { return known_ && (position_ != goal() || excess_ != 0); }

inline std::optional<double> OutputChain::advance(double t) {
  move_to(t);
  if (!known_) return std::nullopt;
  return write_position();
}

inline std::optional<double> OutputChain::track(double v, double t) {
  // As set_target() then advance() with no slew: the time noted, the target taken unless it is
  // not finite or inside the deadband, and the position at the target.
  if (!std::isfinite(v)) ++rejected_;
  else if (!(has_target_ && std::fabs(v - target_) < p_.deadband)) target_ = v, has_target_ = true;
  note_time(t);
  if (has_target_) position_ = target_;
  return write_position();
}

inline std::optional<double> OutputChain::write_position() {
  device_ = to_device(position_) + excess_;
  if (ever_written_ && device_ == written_) return std::nullopt;
  if (last_clamped_) ++clamps_;
  ever_written_ = true;
  written_ = device_;
  return device_;
}

}  // namespace pb
