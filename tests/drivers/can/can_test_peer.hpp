#pragma once
// Test helpers for the CAN driver without a kernel CAN stack: a socketpair(SOCK_SEQPACKET)
// carries whole 16-byte can_frames both ways, one end injected as the driver's socket.
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/can/can_driver.hpp"

namespace pb::can::testing {

struct Recorder : drivers::DriverEvents {
  struct Sample {
    drivers::ChannelId channel;
    double value;
  };
  std::vector<Sample> samples;
  std::vector<std::size_t> batches;  // the size of each on_samples() delivery, in order
  std::vector<std::string> order;    // "samples N" / "state S", as delivered
  std::vector<drivers::ChannelId> stale;
  std::vector<std::pair<drivers::DeviceState, std::string>> states;
  void on_sample(drivers::ChannelId c, double v, drivers::Clock::time_point) override { samples.push_back({c, v}); }
  void on_samples(std::span<const drivers::Sample> batch, drivers::Clock::time_point t) override {
    batches.push_back(batch.size());
    order.push_back("samples " + std::to_string(batch.size()));
    DriverEvents::on_samples(batch, t);
  }
  void on_stale(drivers::ChannelId c) override { stale.push_back(c); }
  void on_state(drivers::DeviceState s, std::string_view why) override {
    states.emplace_back(s, std::string(why));
    order.push_back("state " + std::string(drivers::to_string(s)));
  }
};

// Each open() makes a new pair; `peer` is the test's end of the latest one (-1 once closed).
struct PairOpener {
  std::shared_ptr<int> peer = std::make_shared<int>(-1);
  std::shared_ptr<int> opens = std::make_shared<int>(0);
  std::shared_ptr<bool> fail = std::make_shared<bool>(false);
  SocketOpener opener() const {
    return [peer = peer, opens = opens, fail = fail](const std::vector<KernelFilter>&, std::string& why) {
      if (*fail) {
        why = "interface down (test)";
        return -1;
      }
      int sv[2];
      if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, sv) != 0) {
        why = "socketpair failed";
        return -1;
      }
      ::fcntl(sv[0], F_SETFL, O_NONBLOCK);
      if (*peer >= 0) ::close(*peer);
      *peer = sv[1];
      ++*opens;
      return sv[0];
    };
  }
  ~PairOpener() {
    if (peer.use_count() == 1 && *peer >= 0) ::close(*peer);
  }
};

inline void send_frame(int fd, std::uint32_t can_id, std::vector<std::uint8_t> data) {
  can_frame f{};
  f.can_id = can_id;
  f.len = static_cast<std::uint8_t>(data.size());
  if (!data.empty()) std::memcpy(f.data, data.data(), data.size());
  ASSERT_EQ(::write(fd, &f, sizeof f), static_cast<ssize_t>(sizeof f));
}

// The next frame the driver sent, waiting up to 5 s (a bound on a hang, not a timing check).
inline std::optional<can_frame> receive_frame(int fd, int wait_ms = 5000) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, wait_ms) != 1) return std::nullopt;
  can_frame f{};
  if (::read(fd, &f, sizeof f) != static_cast<ssize_t>(sizeof f)) return std::nullopt;
  return f;
}

inline std::vector<std::uint8_t> payload(const can_frame& f) { return {f.data, f.data + f.len}; }

// Runs the loop until `done` (bounded at 5 s so a bug fails instead of hanging).
inline bool run_until(boost::asio::io_context& loop, const std::function<bool()>& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    if (loop.stopped()) loop.restart();
    loop.run_one_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace pb::can::testing
