#pragma once
// A rotary encoder: detents in, a dataref value stepped up and down.
//
// Two sources:
//   quadrature  two lines a and b (on_line). The state (a,b) follows the Gray code
//               00 -> 01 -> 11 -> 10 -> 00 for one direction (+1, "up": b leads) and the
//               reverse for the other. on_line() reports one line at a time (edge events),
//               on_lines() both at once (sampled). Every valid transition adds ±1 to a
//               counter. The state first reported is taken as a rest state (the knob sits
//               in a detent); with 4 transitions per detent that state is the rest, with 2
//               both states of the same a^b are. On arriving at a rest state the counter is
//               settled: at least half a detent one way makes one detent that way, and the
//               counter restarts at 0; so contact bounce (a 0->1->0) never counts, and a
//               missed transition neither loses a detent nor shifts the count against the
//               clicks. With 1 transition per detent every transition is a detent.
//               A transition where both lines changed at once (only visible to on_lines())
//               is invalid: its direction is unknowable, so it does not count (the state is
//               resynchronised) and invalid_transitions() counts it.
//   buttons     on_up(t) / on_down(t): one detent per call (the runtime calls it on a press
//               edge of the up or down button).
//
// Parameters (YAML key = field name):
//   detent   transitions per detent: 1, 2 or 4 (default 4; quadrature only).
//   step     dataref units per detent (default 1).
//   accel    table [[detents_per_second, multiplier], ...] (default none = multiplier 1).
//            Each detent adds step * accel(rate). rate = 1 / (time since the previous detent
//            in the same direction); the first detent, or one after a reversal, has rate 0.
//            rate(t) decays as the knob rests (it can only fall, as 1 / time since the last
//            detent), so the next detent after a pause is slow again: no "stuck fast".
//   min,max  dataref limits (default -inf, +inf).
//   wrap     bool (default false = clamp at min/max). With wrap the value lives in
//            [min, max): max is the value that equals min (360 for a heading, 1000 for the
//            kHz of a COM frequency), so 359 + 1 -> 0. Wrap needs finite min < max.
//   reverse  bool (default false): swaps the quadrature direction (encoder wired the
//            other way; buttons are swapped by naming them the other way round).
//
// Lifecycle: the value starts at 0 (clamped/wrapped into the limits) until set_value() gives
// the sim's value; the runtime calls set_value() whenever the sim changes the dataref. The
// quadrature state is unknown until each line has been reported once (set_lines() or
// on_line()); the first report of a line only records its level. No allocation.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "io/piecewise_linear.hpp"

namespace pb {

struct EncoderParams {
  int detent = 4;
  double step = 1.0;
  std::optional<PiecewiseLinear> accel;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool wrap = false;
  bool reverse = false;
};

class EncoderInput {
 public:
  static std::optional<std::string> validate(const EncoderParams& p);
  explicit EncoderInput(EncoderParams p);

  // Line `which` (0 = a, 1 = b) is now `level` at time t. Returns the new dataref value when a
  // detent changed it, else nullopt (no detent, or clamped at a limit).
  std::optional<double> on_line(int which, bool level, double t);
  // Both lines sampled at once (a HID report, a register, a polled port): here a change of
  // both lines between two samples is detectable, and is an invalid transition.
  std::optional<double> on_lines(bool a, bool b, double t);
  // Both lines' levels at once, without counting (the driver's state on (re)connect).
  void set_lines(bool a, bool b);

  std::optional<double> on_up(double t) { return detent(+1, t); }
  std::optional<double> on_down(double t) { return detent(-1, t); }

  // The sim changed the dataref: continue from v (clamped or wrapped into the limits).
  void set_value(double v);
  double value() const { return value_; }

  // The detent rate (detents per second) as of time t, for acceleration and the monitor.
  double rate(double t) const;

  std::uint64_t invalid_transitions() const { return invalid_; }
  std::int64_t detents() const { return detents_; }  // net count, + up, - down

 private:
  std::optional<double> detent(int dir, double t);
  std::optional<double> step_to(int next_state, double t);
  bool at_rest(int state) const;
  double limit(double v) const;

  EncoderParams p_;
  double value_ = 0.0;
  int state_ = 0;             // (a << 1) | b
  int known_ = 0;             // bit 0: a known, bit 1: b known
  int rest_ = 0;              // the state the knob rests in (first state seen)
  int count_ = 0;             // transitions since the last rest state, + up, - down
  int last_dir_ = 0;          // direction of the last detent
  double last_detent_t_ = 0;  // time of the last detent
  double last_rate_ = 0;      // rate measured at the last detent
  std::uint64_t invalid_ = 0;
  std::int64_t detents_ = 0;
};

}  // namespace pb
