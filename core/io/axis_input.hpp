#pragma once
// An analogue axis (pot, Hall sensor, HID axis): raw samples in, one dataref value out.
//
// The chain, always in this order:
//   raw --calibrate--> v --invert--> --deadzone/deadzone_ends--> --curve--> target
//       --smooth--> output --min_change--> reported to the bus
//
// Parameters (YAML key = field name; "range" below = [calibrate.y_min(), calibrate.y_max()],
// the calibrated output range, in the dataref's units):
//   calibrate      table [[raw, value], ...] (raw units -> dataref units); clamps outside.
//                  Default: none (identity: raw passes through; then invert, deadzone,
//                  deadzone_ends and an exponent curve have no range to work in, and
//                  validate() rejects them).
//   invert         bool, default false: v -> lo + hi - v within the range.
//   centre         dataref units, default none. With a centre the axis is bipolar (a yoke:
//                  lo..centre..hi); without, unipolar (a throttle: lo..hi).
//   deadzone       dataref units, default 0: half-width of the centre deadzone: values within
//                  centre ± deadzone give exactly centre. Needs centre.
//   deadzone_ends  dataref units, [at lo, at hi], default [0, 0]: within that distance of an
//                  end the value is exactly that end.
//                  Outside the deadzones the rest is rescaled linearly so the output still
//                  spans lo..hi and stays continuous (no step at a deadzone's edge).
//   curve          response curve, default linear. Either an exponent (> 0; 1 = linear;
//                  2 = finer near the centre): u -> u^exponent on the distance from the
//                  centre (or from lo without a centre), normalised to each side, sign kept;
//                  or a table [[in, out], ...] in dataref units.
//   smooth         seconds, default 0 (none): time constant tau of a first-order low-pass,
//                  y += (1 - exp(-dt/tau)) * (target - y) with dt since the last update, so
//                  it gives the same result whatever the sample or tick rate.
//   min_change     dataref units, default 0 (any change): a new output is reported only when
//                  it differs from the last reported one by more than this (noisy pots must
//                  not flood the sim). Reaching lo, hi, centre or the settled target is always
//                  reported so the sim ends at the true value.
//   settle_epsilon dataref units, default 0 = auto (1e-6 of the range width, or 1e-6):
//                  smoothing is settled when within this of the target.
//
// Lifecycle / states:
//   fresh     no sample yet; the first on_sample() reports its value (no smoothing history).
//   settled   output == target; settling() false; advance() returns nullopt.
//   settling  output moving toward target (smooth > 0 only); the runtime calls advance(t)
//             from a timer while settling() is true; when within settle_epsilon, the output
//             becomes exactly the target, is reported, and settling() turns false.
// Time: t is monotonic seconds from the caller's clock; a t earlier than the last is taken
// as no time passed. No allocation per sample. Non-finite raw samples are ignored (counted).
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "io/piecewise_linear.hpp"

namespace pb {

struct AxisCurve {
  double exponent = 1.0;                 // used when table is empty
  std::optional<PiecewiseLinear> table;  // when set, replaces the exponent
};

struct AxisParams {
  PiecewiseLinear calibrate;
  bool invert = false;
  std::optional<double> centre;
  double deadzone = 0.0;
  std::array<double, 2> deadzone_ends{0.0, 0.0};
  AxisCurve curve;
  double smooth = 0.0;
  double min_change = 0.0;
  double settle_epsilon = 0.0;
};

class AxisInput {
 public:
  // The error for the first bad parameter ("deadzone needs centre", ...), or nullopt.
  static std::optional<std::string> validate(const AxisParams& p);

  // p must pass validate(); invalid values are clamped to something harmless.
  explicit AxisInput(AxisParams p);

  // A new raw sample at time t. Returns the value to write to the bus when the reported value
  // changes (see min_change), else nullopt.
  std::optional<double> on_sample(double raw, double t);
  bool settling() const { return settling_; }
  // Back to "no sample yet" (after an outage): the next sample is reported as it is, with no
  // smoothing history and whatever min_change says.
  void restart();
  // Moves the smoothing on to time t (no new sample). Same return rule as on_sample().
  std::optional<double> advance(double t);

  // For the monitor (seeing the raw value while calibrating).
  double raw() const { return raw_; }
  double target() const { return target_; }      // the chain before smoothing
  double output() const { return output_; }      // after smoothing
  double reported() const { return reported_; }  // last value returned to the caller
  bool has_value() const { return started_; }
  std::uint64_t rejected_samples() const { return rejected_; }

  // The chain without smoothing or state: raw -> target. (Pure; used by `check`/`eval`.)
  double shape(double raw) const;

  const AxisParams& params() const { return p_; }

 private:
  [[gnu::always_inline]] std::optional<double> report(bool force);  // force: bypass min_change (inlined: per sample)
  double deadzones(double v) const;
  double apply_curve(double v) const;

  AxisParams p_;
  double lo_ = 0, hi_ = 0;  // calibrated range (meaningful when has_range_)
  bool has_range_ = false;
  // Nothing after calibrate changes a value (no invert, no deadzone, a linear curve): the
  // common lever's whole shaping is its table, and shape() skips the rest (issue 28).
  bool calibrate_only_ = false;
  double epsilon_ = 1e-6;
  double raw_ = 0, target_ = 0, output_ = 0, reported_ = 0;
  double last_t_ = 0;
  bool started_ = false;
  bool settling_ = false;
  std::uint64_t rejected_ = 0;
};

}  // namespace pb
