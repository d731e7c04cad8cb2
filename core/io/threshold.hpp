#pragma once
// A lamp or annunciator from a level: 1 when the value is at or above `level` (or at or below,
// with `below`), else 0. `hysteresis` keeps a lit lamp lit until the value has gone that far
// back past the level, so a value hovering at the level (bus volts at 10.5) does not flicker.
// Non-finite values keep the last state. Pure; no allocation.

namespace pb {

class Threshold {
 public:
  Threshold(double level, bool below, double hysteresis);
  // 1.0 when lit, 0.0 when dark.
  double apply(double value);
  bool lit() const { return lit_; }

 private:
  double level_;
  bool below_;
  double hysteresis_;
  bool lit_ = false;
};

}  // namespace pb
