#pragma once
// Coalescing of the given datarefs: publish() only marks a slot; what is due goes out once per
// loop turn, each slot at most once per min_period. A slot marked again before it went out is
// sent once, with whatever the link holds for it then, so the latest value always goes out last
// and a 1 kHz axis costs the broker 1/min_period messages a second.
//
// Pure (the caller passes the time); take_due() allocates nothing once the vectors have grown.
#include <chrono>
#include <cstddef>
#include <optional>
#include <vector>

namespace pb::mqtt {

class GivePacer {
 public:
  using Clock = std::chrono::steady_clock;

  explicit GivePacer(Clock::duration min_period) : min_period_(min_period) {}

  // Slots [0, n), none pending, none sent.
  void reset(std::size_t n);
  std::size_t size() const { return last_.size(); }

  // The slot has something new to send. False if it was pending already (the earlier state is
  // replaced by the new one: coalesced).
  bool mark(std::size_t slot);
  bool pending(std::size_t slot) const { return slot < pending_.size() && pending_[slot]; }
  bool any_pending() const { return !queue_.empty(); }

  // The pending slots whose period has passed at `now`, in the order they were first marked; they
  // are no longer pending and count as sent at `now`. Valid until the next call.
  const std::vector<std::size_t>& take_due(Clock::time_point now);
  // When the earliest slot still held becomes due; nullopt if none is pending.
  std::optional<Clock::time_point> next_due() const;

  // A send outside take_due() (a confirmation, the re-send on connect): the slot is no longer
  // pending and its period starts at `now`.
  void note_sent(std::size_t slot, Clock::time_point now);
  // When the slot was last sent; nullopt if never.
  std::optional<Clock::time_point> last_sent(std::size_t slot) const;

 private:
  Clock::duration min_period_;
  std::vector<Clock::time_point> last_;  // per slot; time_point::min(): never
  std::vector<unsigned char> pending_;   // per slot
  std::vector<std::size_t> queue_;       // the pending slots, in mark order
  std::vector<std::size_t> due_;         // take_due()'s answer
};

}  // namespace pb::mqtt
