#include "io/threshold.hpp"

#include <cmath>

namespace pb {

Threshold::Threshold(double level, bool below, double hysteresis)
    : level_(level), below_(below), hysteresis_(std::fabs(hysteresis)) {}

double Threshold::apply(double value) {
  if (!std::isfinite(value)) return lit_ ? 1.0 : 0.0;
  // Distance past the level in the lit direction: >= 0 lights it; a lit lamp stays lit until
  // the value is more than the hysteresis back on the dark side.
  const double past = below_ ? level_ - value : value - level_;
  lit_ = lit_ ? past >= -hysteresis_ : past >= 0.0;
  return lit_ ? 1.0 : 0.0;
}

}  // namespace pb
