#pragma once
// Shared by the XPlaneLink socket tests: a listener that records, and waiting for events with a
// generous timeout (never asserting on how long anything took).
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "links/xplane/udp/xplane_link.hpp"
#include "fake_xplane.hpp"
#include "support/run_loop.hpp"
#include "support/wait_until.hpp"

namespace pb::xplane::testing {

struct RecordingListener : LinkListener {
  struct Value {
    std::size_t slot;
    std::string dataref;
    double value;
  };
  std::vector<Value> values;
  std::map<std::string, double> latest;
  std::vector<std::pair<bool, std::string>> states;

  void on_value(std::size_t slot, std::string_view dataref, double value) override {
    values.push_back({slot, std::string(dataref), value});
    latest[std::string(dataref)] = value;
  }
  void on_link_state(bool live, std::string_view why) override { states.emplace_back(live, std::string(why)); }
  bool saw(const std::string& dataref, double v) const {
    auto it = latest.find(dataref);
    return it != latest.end() && it->second == v;
  }
  bool ever(double v) const {
    for (const auto& x : values)
      if (x.value == v) return true;
    return false;
  }
  int live_count() const {
    int n = 0;
    for (const auto& s : states) n += s.first ? 1 : 0;
    return n;
  }
  int stale_count() const { return static_cast<int>(states.size()) - live_count(); }
};

inline constexpr std::chrono::seconds kPatience{15};

// Runs the loop until `done` or the timeout; true if `done`.
inline bool run_until(boost::asio::io_context& io, const std::function<bool()>& done,
                      std::chrono::steady_clock::duration timeout = kPatience) {
  return test::run_loop_until(io, done, timeout, std::chrono::milliseconds(5));
}

// Waits for something the fake sees, without running a loop.
inline bool wait_until(const std::function<bool()>& done, std::chrono::steady_clock::duration timeout = kPatience) {
  return pb::test::wait_until(done, timeout, std::chrono::milliseconds(5));
}

inline XPlaneConfig config_for(const FakeXPlane& sim) {
  XPlaneConfig c;
  c.host = "127.0.0.1";
  c.port = sim.port();
  c.stale_after = 60;  // tests that want staleness say so
  c.dref_min_period = 0;
  return c;
}

// A UDP port free right now (for beacon ports, so parallel tests do not hear each other).
// config_for(sim) with the link stale after `stale_after` seconds without data.
inline XPlaneConfig config_for(const FakeXPlane& sim, double stale_after) {
  XPlaneConfig c = config_for(sim);
  c.stale_after = stale_after;
  return c;
}

// Subscribes `link` to `wanted` and starts it: a failure, with start()'s reason, when it refuses.
inline ::testing::AssertionResult started(XPlaneLink& link, const std::vector<Subscription>& wanted = {}) {
  if (!wanted.empty()) link.set_subscriptions(wanted);
  if (auto why = link.start()) return ::testing::AssertionFailure() << "start() refused: " << *why;
  return ::testing::AssertionSuccess();
}

inline std::uint16_t free_udp_port() {
  boost::asio::io_context io;
  boost::asio::ip::udp::socket s(io, boost::asio::ip::udp::endpoint(boost::asio::ip::udp::v4(), 0));
  return s.local_endpoint().port();
}

inline std::optional<std::int32_t> index_of(const FakeXPlane& sim, const std::string& dataref) {
  for (const auto& [i, s] : sim.subscriptions())
    if (s.dataref == dataref) return i;
  return std::nullopt;
}

}  // namespace pb::xplane::testing
