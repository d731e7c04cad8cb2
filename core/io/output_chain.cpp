#include "io/output_chain.hpp"

#include <algorithm>
#include <cmath>

#include "io/number_text.hpp"

namespace pb {

std::optional<std::string> OutputChain::validate(const OutputParams& p) {
  if (!std::isfinite(p.slew) || p.slew < 0) return "slew must be a rate >= 0 (from units per second; 0 = none)";
  if (!std::isfinite(p.deadband) || p.deadband < 0) return "deadband must be a number >= 0";
  if (p.limits) {
    auto [lo, hi] = *p.limits;
    if (!std::isfinite(lo) || !std::isfinite(hi)) return "limits must be [lo, hi] numbers in device units";
    if (lo > hi)
      return "limits are [lo, hi] with lo <= hi; got lo " + number_text(lo) + " > hi " + number_text(hi);
  }
  if (p.park && !std::isfinite(*p.park)) return "park must be a number (in the block's units)";
  return std::nullopt;
}

OutputChain::OutputChain(OutputParams p) : p_(std::move(p)) {
  if (!std::isfinite(p_.slew) || p_.slew < 0) p_.slew = 0;
  if (!std::isfinite(p_.deadband) || p_.deadband < 0) p_.deadband = 0;
  if (p_.limits && (*p_.limits)[0] > (*p_.limits)[1]) std::swap((*p_.limits)[0], (*p_.limits)[1]);
  if (p_.park && !std::isfinite(*p_.park)) p_.park.reset();
  if (p_.calibrate.invertible()) inverse_ = p_.calibrate.inverse();
  device_rate_ = max_device_rate();
  if (device_rate_ && *device_rate_ <= 0) device_rate_.reset();  // a flat table: nothing to slew
  if (p_.park) {
    // The device rests where the last stop parked it.
    position_ = *p_.park;
    known_ = true;
    device_ = to_device(position_);
  }
}

void OutputChain::rest(Rest how, double t) {
  if (rest_ == Rest::tracking) {
    // The device is where it was last written, not where the slew toward a value that is no
    // longer true would have taken it since: time passes, the position stays.
    if (std::isfinite(t)) {
      last_t_ = time_known_ ? std::max(last_t_, t) : t;
      time_known_ = true;
    }
  } else {
    move_to(t);
  }
  if (rest_ == how) return;
  if (rest_ == Rest::tracking || how == Rest::held) hold_ = position_;
  rest_ = how;
}

void OutputChain::park(double t) { rest(Rest::parked, t); }

void OutputChain::hold(double t) { rest(Rest::held, t); }

void OutputChain::unpark(double t) {
  move_to(t);
  rest_ = Rest::tracking;
  if (!known_ && has_target_) {
    position_ = target_;  // nothing to slew from
    known_ = true;
  }
}

void OutputChain::arrive(double t) {
  move_to(t);
  excess_ = 0;
  if (known_) position_ = goal();
}

void OutputChain::set_position(double from_units) {
  if (!std::isfinite(from_units)) return;
  position_ = from_units;
  known_ = true;
  excess_ = 0;
  if (rest_ != Rest::tracking) hold_ = from_units;
  // The device may have lost its command (reconnect): the next advance() writes the value of
  // where it is, and slews on from there.
  ever_written_ = false;
}

bool OutputChain::set_device_position(double device_units) {
  if (!inverse_ || !std::isfinite(device_units)) return false;
  if (p_.limits) device_units = std::clamp(device_units, (*p_.limits)[0], (*p_.limits)[1]);
  set_position(inverse_->eval(device_units));  // the inverse is clamped to the table's ends
  take_back(device_units);
  return true;
}

void OutputChain::resume_from_device(double device_units) {
  if (!std::isfinite(device_units) || set_device_position(device_units) || !known_) return;
  if (p_.limits) device_units = std::clamp(device_units, (*p_.limits)[0], (*p_.limits)[1]);
  set_position(position_);
  take_back(device_units);
}

void OutputChain::take_back(double device_units) {
  excess_ = device_units - to_device(position_);
  // Without a slew nothing slews: the device goes where the position says at once.
  if (!device_rate_ || std::fabs(excess_) <= 1e-9 * std::max(1.0, std::fabs(device_units))) excess_ = 0;
}

std::optional<double> OutputChain::park_device_value() const {
  if (!p_.park) return std::nullopt;
  double d = p_.calibrate.eval(*p_.park);
  if (p_.limits) d = std::clamp(d, (*p_.limits)[0], (*p_.limits)[1]);
  return d;
}

std::optional<double> OutputChain::max_device_rate() const {
  if (p_.slew <= 0) return std::nullopt;
  double slope = p_.calibrate.is_identity() ? 1.0 : 0.0;
  const auto pts = p_.calibrate.points();
  for (std::size_t i = 1; i < pts.size(); ++i)
    slope = std::max(slope, std::fabs((pts[i].y - pts[i - 1].y) / (pts[i].x - pts[i - 1].x)));
  return p_.slew * slope;
}

}  // namespace pb
