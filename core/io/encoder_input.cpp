#include "io/encoder_input.hpp"

#include <algorithm>
#include <cmath>

namespace pb {

namespace {
// Position of each state (a << 1 | b) along the Gray cycle 00 -> 01 -> 11 -> 10.
constexpr int kGrayPos[4] = {0, 1, 3, 2};
}  // namespace

std::optional<std::string> EncoderInput::validate(const EncoderParams& p) {
  if (p.detent != 1 && p.detent != 2 && p.detent != 4)
    return "detent (transitions per detent) must be 1, 2 or 4; got " + std::to_string(p.detent);
  if (!std::isfinite(p.step) || !(p.step > 0)) return "step must be a number > 0 (use reverse to swap direction)";
  if (std::isnan(p.min) || std::isnan(p.max) || p.min > p.max) return "min must be <= max";
  if (p.wrap && !(std::isfinite(p.min) && std::isfinite(p.max) && p.min < p.max))
    return "wrap needs finite min < max (max is the value that equals min, e.g. 0 and 360)";
  if (p.accel) {
    auto pts = p.accel->points();
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (!(pts[i].y > 0)) return "accel point " + std::to_string(i) + ": the multiplier must be > 0";
  }
  return std::nullopt;
}

EncoderInput::EncoderInput(EncoderParams p) : p_(std::move(p)) {
  if (p_.detent != 1 && p_.detent != 2) p_.detent = 4;
  if (!std::isfinite(p_.step) || !(p_.step > 0)) p_.step = 1;
  if (!(p_.min <= p_.max)) p_.min = p_.max = 0;
  if (p_.wrap && !(std::isfinite(p_.min) && std::isfinite(p_.max) && p_.min < p_.max)) p_.wrap = false;
  value_ = limit(0.0);
}

double EncoderInput::limit(double v) const {
  if (!p_.wrap) return std::clamp(v, p_.min, p_.max);
  const double period = p_.max - p_.min;
  double r = std::fmod(v - p_.min, period);
  if (r < 0) r += period;
  double out = p_.min + r;
  return out >= p_.max ? p_.min : out;  // rounding can land exactly on max: that is min
}

void EncoderInput::set_value(double v) {
  if (std::isfinite(v)) value_ = limit(v);
}

void EncoderInput::set_lines(bool a, bool b) {
  state_ = (a ? 2 : 0) | (b ? 1 : 0);
  rest_ = state_;
  known_ = 3;
  count_ = 0;
}

std::optional<double> EncoderInput::on_line(int which, bool level, double t) {
  if (which != 0 && which != 1) return std::nullopt;
  const int bit = which == 0 ? 2 : 1;
  const int known_bit = which == 0 ? 1 : 2;
  const int next = level ? (state_ | bit) : (state_ & ~bit);
  if (!(known_ & known_bit)) {
    known_ |= known_bit;
    state_ = next;
    rest_ = next;  // the knob sits in a detent when the driver first reports it
    return std::nullopt;
  }
  return step_to(next, t);
}

std::optional<double> EncoderInput::on_lines(bool a, bool b, double t) {
  if (known_ != 3) {
    set_lines(a, b);
    return std::nullopt;
  }
  return step_to((a ? 2 : 0) | (b ? 1 : 0), t);
}

bool EncoderInput::at_rest(int state) const {
  if (p_.detent == 4) return state == rest_;
  // 2 per detent: the two rest states are those with the same a^b as the first one seen.
  auto parity = [](int s) { return ((s >> 1) ^ s) & 1; };
  return parity(state) == parity(rest_);
}

std::optional<double> EncoderInput::step_to(int next, double t) {
  if (known_ != 3) {  // the other line is still unknown: just record
    state_ = next;
    return std::nullopt;
  }
  const int diff = (kGrayPos[next] - kGrayPos[state_]) & 3;
  state_ = next;
  if (diff == 0) return std::nullopt;
  if (diff == 2) {
    // Both lines changed: the direction is unknowable, so the counter stays; arriving at a
    // rest state below still settles what the counter says.
    ++invalid_;
  } else {
    int dir = diff == 1 ? +1 : -1;
    if (p_.reverse) dir = -dir;
    count_ += dir;
  }
  if (p_.detent == 1) {
    if (count_ == 0) return std::nullopt;
    const int dir = count_ > 0 ? +1 : -1;
    count_ = 0;
    return detent(dir, t);
  }
  if (!at_rest(state_)) return std::nullopt;
  // Back in a detent: a turn counts if it got at least half way, so one missed transition
  // does not lose a detent or leave the counter out of step with the clicks.
  const int c = count_;
  count_ = 0;
  if (2 * c >= p_.detent) return detent(+1, t);
  if (2 * c <= -p_.detent) return detent(-1, t);
  return std::nullopt;
}

double EncoderInput::rate(double t) const {
  if (last_dir_ == 0) return 0.0;
  const double dt = t - last_detent_t_;
  if (dt <= 0) return last_rate_;
  return std::min(last_rate_, 1.0 / dt);
}

std::optional<double> EncoderInput::detent(int dir, double t) {
  double r = 0.0;
  if (last_dir_ == dir) {
    const double dt = t - last_detent_t_;
    // Two detents in one timestamp (a batched report): keep the last measured rate.
    r = dt > 0 ? 1.0 / dt : last_rate_;
  }
  last_rate_ = r;
  last_detent_t_ = t;
  last_dir_ = dir;
  detents_ += dir;
  const double mult = p_.accel ? p_.accel->eval(r) : 1.0;
  const double v = limit(value_ + dir * p_.step * mult);
  if (v == value_) return std::nullopt;
  value_ = v;
  return v;
}

}  // namespace pb
