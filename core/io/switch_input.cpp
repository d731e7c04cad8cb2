#include "io/switch_input.hpp"

#include <cmath>

#include "io/number_text.hpp"

namespace pb {

std::optional<std::string> SwitchInput::validate(const SwitchParams& p) {
  if (!std::isfinite(p.on) || !std::isfinite(p.off)) return "on and off must be numbers";
  if (!std::isfinite(p.default_value)) return "default must be a number";
  if (p.mode == SwitchMode::multi) {
    if (p.positions.empty()) return "a multi-position switch needs positions: one value per channel";
    for (std::size_t i = 0; i < p.positions.size(); ++i)
      if (!std::isfinite(p.positions[i])) return "positions[" + std::to_string(i) + "] must be a number";
  }
  if (p.mode == SwitchMode::analog) {
    if (!std::isfinite(p.hysteresis[0]) || !std::isfinite(p.hysteresis[1]))
      return "hysteresis must be [lo, hi] numbers";
    if (p.hysteresis[0] > p.hysteresis[1])
      return "hysteresis is [lo, hi] with lo <= hi (off below lo, on above hi); got lo " +
             number_text(p.hysteresis[0]) + " > hi " + number_text(p.hysteresis[1]);
  }
  return std::nullopt;
}

SwitchInput::SwitchInput(SwitchParams p) : p_(std::move(p)) {
  if (p_.mode == SwitchMode::multi && p_.positions.empty()) p_.positions.push_back(p_.default_value);
  if (p_.hysteresis[0] > p_.hysteresis[1]) std::swap(p_.hysteresis[0], p_.hysteresis[1]);
  active_.assign(channels(), 0);
  order_.assign(channels(), 0);
  value_ = p_.mode == SwitchMode::multi ? p_.default_value : p_.off;
}

std::size_t SwitchInput::channels() const { return p_.mode == SwitchMode::multi ? p_.positions.size() : 1; }

bool SwitchInput::active(std::size_t index) const { return index < active_.size() && active_[index]; }

double SwitchInput::compute() const {
  switch (p_.mode) {
    case SwitchMode::momentary:
    case SwitchMode::analog:
      return active_[0] ? p_.on : p_.off;
    case SwitchMode::toggle:  // decided by the press edge in on_channel()
      return value_;
    case SwitchMode::multi: {
      std::size_t best = 0, best_stamp = 0;
      for (std::size_t i = 0; i < order_.size(); ++i)
        if (order_[i] > best_stamp) best_stamp = order_[i], best = i;
      return best_stamp ? p_.positions[best] : p_.default_value;
    }
  }
  return value_;
}

std::optional<double> SwitchInput::on_channel(std::size_t index, double raw, double /*t*/) {
  if (index >= active_.size() || std::isnan(raw)) return std::nullopt;
  const bool digital = p_.invert ? raw == 0 : raw != 0;
  const bool was = active_[index];
  double toggled = value_;
  switch (p_.mode) {
    case SwitchMode::momentary:
      active_[0] = digital;
      break;
    case SwitchMode::toggle:
      // Only the press edge flips; release and repeated "pressed" reports do nothing.
      if (digital && !was) toggled = value_ == p_.on ? p_.off : p_.on;
      active_[0] = digital;
      break;
    case SwitchMode::multi:
      if (digital && !was) order_[index] = ++stamp_;
      if (!digital) order_[index] = 0;
      active_[index] = digital;
      break;
    case SwitchMode::analog:
      if (raw > p_.hysteresis[1]) active_[0] = 1;
      else if (raw < p_.hysteresis[0]) active_[0] = 0;
      break;
  }
  const double v = p_.mode == SwitchMode::toggle ? toggled : compute();
  const bool first = !reported_once_;
  reported_once_ = true;
  if (!first && v == value_) return std::nullopt;
  value_ = v;
  return v;
}

}  // namespace pb
