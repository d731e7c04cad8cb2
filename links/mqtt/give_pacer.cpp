#include "links/mqtt/give_pacer.hpp"

namespace pb::mqtt {

namespace {
constexpr auto kNever = GivePacer::Clock::time_point::min();
}

void GivePacer::reset(std::size_t n) {
  last_.assign(n, kNever);
  pending_.assign(n, 0);
  queue_.clear();
  due_.clear();
}

bool GivePacer::mark(std::size_t slot) {
  if (slot >= pending_.size()) return false;
  if (pending_[slot]) return false;
  pending_[slot] = 1;
  queue_.push_back(slot);
  return true;
}

const std::vector<std::size_t>& GivePacer::take_due(Clock::time_point now) {
  due_.clear();
  std::size_t kept = 0;
  for (std::size_t slot : queue_) {
    if (!pending_[slot]) continue;  // sent meanwhile by note_sent()
    if (last_[slot] == kNever || now - last_[slot] >= min_period_) {
      pending_[slot] = 0;
      last_[slot] = now;
      due_.push_back(slot);
    } else {
      queue_[kept++] = slot;
    }
  }
  queue_.resize(kept);
  return due_;
}

std::optional<GivePacer::Clock::time_point> GivePacer::next_due() const {
  std::optional<Clock::time_point> best;
  for (std::size_t slot : queue_) {
    if (!pending_[slot]) continue;
    const auto due = last_[slot] == kNever ? Clock::time_point{} : last_[slot] + min_period_;
    if (!best || due < *best) best = due;
  }
  return best;
}

void GivePacer::note_sent(std::size_t slot, Clock::time_point now) {
  if (slot >= last_.size()) return;
  pending_[slot] = 0;  // its entry in queue_ is skipped (and dropped) by the next take_due()
  last_[slot] = now;
}

std::optional<GivePacer::Clock::time_point> GivePacer::last_sent(std::size_t slot) const {
  if (slot >= last_.size() || last_[slot] == kNever) return std::nullopt;
  return last_[slot];
}

}  // namespace pb::mqtt
