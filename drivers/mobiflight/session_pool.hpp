#pragma once
// Open board sessions nobody owns for a moment, kept so their boards are not reset again:
//   - a panel reload recreates every driver; the old driver parks its session here and the new
//     one (same port or serial) claims it in the same loop turn: no DTR reset, no re-upload when
//     nothing changed. A session left unclaimed is closed on the loop's next turn (the reload
//     dropped the device);
//   - `match: { serial }` opens boards to learn their serial; one that belongs to another
//     device of the same panel is parked for `keep` (a few seconds) for that device to claim.
// One pool per io_context (an Asio service of it), used on that loop's thread only: the pool's
// timers and sessions belong to that loop and are closed with it, never after it.
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <memory>
#include <string>

#include "drivers/mobiflight/board_session.hpp"

namespace pb::mobiflight {

class SessionPool : public boost::asio::io_context::service {
 public:
  static inline boost::asio::io_context::id id;
  // The pool of `loop`, made on first use.
  static SessionPool& of(boost::asio::io_context& loop);
  explicit SessionPool(boost::asio::io_context& loop);

  // keep 0: until the loop's next turn.
  void park(std::unique_ptr<BoardSession> s, std::chrono::milliseconds keep = std::chrono::milliseconds(0));
  // The parked session on `port` (the same node, through links), or nullptr.
  std::unique_ptr<BoardSession> claim_port(const std::string& port);
  // The parked session of the board with this MobiFlight serial, or nullptr.
  std::unique_ptr<BoardSession> claim_serial(const std::string& serial);
  // Whether a parked or live session of this process has `port` open (match: skips those).
  bool parked(const std::string& port) const;
  std::size_t size() const;

 private:
  // The loop is going away: close what is still parked while its services exist.
  void shutdown() override;
  struct Entry;
  std::vector<std::shared_ptr<Entry>> entries_;
};

// The same device node: `a` and `b` resolve to one file (a by-id link and its /dev/ttyACM0).
bool same_node(const std::string& a, const std::string& b);

}  // namespace pb::mobiflight
