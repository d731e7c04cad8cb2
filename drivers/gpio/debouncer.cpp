#include "drivers/gpio/debouncer.hpp"

namespace pb::gpio {

void Debouncer::reset(bool level) {
  known_ = true;
  stable_ = level;
  pending_ = false;
}

std::optional<Debouncer::Change> Debouncer::feed(bool level, Clock::time_point t) {
  if (!known_) {
    // No level read yet: the first edge says where the line is now.
    reset(level);
    return Change{level, t};
  }
  if (window_ == Clock::duration::zero()) {
    if (level == stable_) return std::nullopt;
    stable_ = level;
    return Change{level, t};
  }
  if (level == stable_) {
    pending_ = false;  // bounced back before the window ended
    return std::nullopt;
  }
  if (!pending_ || pending_level_ != level) {
    pending_ = true;
    pending_level_ = level;
    pending_since_ = t;
  }
  return std::nullopt;
}

std::optional<Debouncer::Clock::time_point> Debouncer::deadline() const {
  if (!pending_) return std::nullopt;
  return pending_since_ + window_;
}

std::optional<Debouncer::Change> Debouncer::poll(Clock::time_point now) {
  if (!pending_ || now < pending_since_ + window_) return std::nullopt;
  pending_ = false;
  stable_ = pending_level_;
  return Change{stable_, pending_since_};
}

}  // namespace pb::gpio
