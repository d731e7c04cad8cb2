#include "io/axis_input.hpp"

#include <algorithm>
#include <cmath>

#include "io/number_text.hpp"

namespace pb {

namespace {
bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0; }
}  // namespace

std::optional<std::string> AxisInput::validate(const AxisParams& p) {
  const bool has_table = !p.calibrate.is_identity();
  const double lo = p.calibrate.y_min(), hi = p.calibrate.y_max();
  const bool has_range = has_table && hi > lo;
  const bool ends = p.deadzone_ends[0] != 0 || p.deadzone_ends[1] != 0;
  const bool exponent = !p.curve.table && p.curve.exponent != 1.0;
  const char* needs_range = p.invert ? "invert"
                            : p.centre ? "centre"
                            : p.deadzone != 0 ? "deadzone"
                            : ends ? "deadzone_ends"
                            : exponent ? "curve (an exponent)"
                                       : nullptr;
  if (needs_range && !has_range)
    return std::string(needs_range) +
           " needs calibrate with at least two different output values: it works within the calibrated range";
  if (!finite_nonneg(p.deadzone)) return "deadzone must be a number >= 0";
  if (!finite_nonneg(p.deadzone_ends[0]) || !finite_nonneg(p.deadzone_ends[1]))
    return "deadzone_ends must be numbers >= 0";
  if (p.deadzone != 0 && !p.centre) return "deadzone (around the centre) needs centre";
  if (p.centre) {
    double c = *p.centre;
    if (!std::isfinite(c) || !(c > lo && c < hi))
      return "centre must lie strictly inside the calibrated range (" + number_text(lo) + " .. " +
             number_text(hi) + ")";
    if (!(c - lo > p.deadzone + p.deadzone_ends[0]) || !(hi - c > p.deadzone + p.deadzone_ends[1]))
      return "deadzone and deadzone_ends together cover a whole side of the centre: nothing would be left to move";
  } else if (has_range && !(hi - lo > p.deadzone_ends[0] + p.deadzone_ends[1])) {
    return "deadzone_ends together cover the whole calibrated range: nothing would be left to move";
  }
  if (!p.curve.table && !(std::isfinite(p.curve.exponent) && p.curve.exponent > 0))
    return "curve exponent must be a number > 0 (1 = linear)";
  if (!finite_nonneg(p.smooth)) return "smooth must be a time constant in seconds >= 0";
  if (!finite_nonneg(p.min_change)) return "min_change must be a number >= 0";
  if (!finite_nonneg(p.settle_epsilon)) return "settle_epsilon must be a number >= 0";
  return std::nullopt;
}

AxisInput::AxisInput(AxisParams p) : p_(std::move(p)) {
  lo_ = p_.calibrate.y_min();
  hi_ = p_.calibrate.y_max();
  has_range_ = !p_.calibrate.is_identity() && hi_ > lo_;
  // Clamp what validate() would reject, so a bad value degrades instead of producing NaN.
  auto nonneg = [](double& v) { if (!(v >= 0) || !std::isfinite(v)) v = 0; };
  nonneg(p_.deadzone);
  nonneg(p_.deadzone_ends[0]);
  nonneg(p_.deadzone_ends[1]);
  nonneg(p_.smooth);
  nonneg(p_.min_change);
  nonneg(p_.settle_epsilon);
  if (!(p_.curve.exponent > 0) || !std::isfinite(p_.curve.exponent)) p_.curve.exponent = 1;
  if (!has_range_) {
    p_.invert = false;
    p_.centre.reset();
    p_.deadzone = 0;
    p_.deadzone_ends = {0, 0};
    if (!p_.curve.table) p_.curve.exponent = 1;
  } else if (p_.centre && !(*p_.centre > lo_ && *p_.centre < hi_)) {
    p_.centre.reset();
  }
  if (!p_.centre) p_.deadzone = 0;
  const bool no_deadzones = !has_range_ || (!p_.centre && p_.deadzone_ends[0] == 0 && p_.deadzone_ends[1] == 0);
  const bool linear_curve = !p_.curve.table && (p_.curve.exponent == 1.0 || !has_range_);
  calibrate_only_ = !p_.invert && no_deadzones && linear_curve;
  epsilon_ = p_.settle_epsilon > 0 ? p_.settle_epsilon : (has_range_ ? 1e-6 * (hi_ - lo_) : 1e-6);
}

// Maps [from_a, from_b] linearly onto [to_a, to_b]; saturates outside. from_a != from_b.
static double rescale(double v, double from_a, double from_b, double to_a, double to_b) {
  double f = std::clamp((v - from_a) / (from_b - from_a), 0.0, 1.0);
  return to_a + f * (to_b - to_a);
}

double AxisInput::deadzones(double v) const {
  if (!has_range_) return v;
  const double e0 = p_.deadzone_ends[0], e1 = p_.deadzone_ends[1];
  if (!p_.centre) {
    if (e0 == 0 && e1 == 0) return v;
    return rescale(v, lo_ + e0, hi_ - e1, lo_, hi_);
  }
  const double c = *p_.centre, dz = p_.deadzone;
  if (v >= c + dz) return rescale(v, c + dz, hi_ - e1, c, hi_);
  if (v <= c - dz) return rescale(v, c - dz, lo_ + e0, c, lo_);
  return c;
}

double AxisInput::apply_curve(double v) const {
  if (p_.curve.table) return p_.curve.table->eval(v);
  const double e = p_.curve.exponent;
  if (e == 1.0 || !has_range_) return v;
  auto shape = [e](double u) { return std::pow(std::clamp(u, 0.0, 1.0), e); };
  if (!p_.centre) return lo_ + (hi_ - lo_) * shape((v - lo_) / (hi_ - lo_));
  const double c = *p_.centre;
  if (v >= c) return c + (hi_ - c) * shape((v - c) / (hi_ - c));
  return c - (c - lo_) * shape((c - v) / (c - lo_));
}

double AxisInput::shape(double raw) const {
  double v = p_.calibrate.eval(raw);
  if (calibrate_only_) return v;
  if (p_.invert) v = lo_ + hi_ - v;
  v = deadzones(v);
  return apply_curve(v);
}

void AxisInput::restart() {
  started_ = false;
  settling_ = false;
}

std::optional<double> AxisInput::on_sample(double raw, double t) {
  if (!std::isfinite(raw) || !std::isfinite(t)) {
    ++rejected_;
    return std::nullopt;
  }
  raw_ = raw;
  target_ = shape(raw);
  if (!started_) {
    // No history to smooth from: start at the value itself.
    started_ = true;
    output_ = target_;
    last_t_ = t;
    settling_ = false;
    reported_ = output_;
    return output_;
  }
  if (p_.smooth <= 0) {
    last_t_ = std::max(last_t_, t);
    output_ = target_;
    settling_ = false;
    return report(false);
  }
  settling_ = true;
  return advance(t);
}

std::optional<double> AxisInput::advance(double t) {
  if (!settling_ || !std::isfinite(t)) return std::nullopt;
  const double dt = std::max(0.0, t - last_t_);
  last_t_ = std::max(last_t_, t);
  // Exact solution of dy/dt = (target - y) / tau over dt with the target held: composing two
  // steps of dt1 and dt2 equals one step of dt1 + dt2, so the tick rate does not matter.
  output_ += (1.0 - std::exp(-dt / p_.smooth)) * (target_ - output_);
  bool just_settled = false;
  if (std::fabs(target_ - output_) <= epsilon_) {
    output_ = target_;
    settling_ = false;
    just_settled = true;
  }
  return report(just_settled);
}

inline std::optional<double> AxisInput::report(bool force) {
  const double out = output_;
  if (out == reported_) return std::nullopt;
  bool landmark = force || (has_range_ && (out == lo_ || out == hi_)) || (p_.centre && out == *p_.centre);
  if (!landmark && !(std::fabs(out - reported_) > p_.min_change)) return std::nullopt;
  reported_ = out;
  return out;
}

}  // namespace pb
