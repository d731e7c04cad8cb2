#pragma once
// Shared by the MqttLink tests against a real broker: a listener that records, a "panel" (a link
// and its listener), and waiting for what the links see with a generous timeout, never asserting
// on how long anything took.
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "links/mqtt/mqtt_link.hpp"
#include "mosquitto_broker.hpp"
#include "raw_client.hpp"
#include "support/run_loop.hpp"

namespace pb::mqtt::testing {

inline constexpr std::chrono::seconds kPatience{20};

struct Recorder : ShareListener {
  std::vector<std::pair<std::size_t, double>> values;
  std::map<std::size_t, double> latest;
  std::map<std::size_t, std::string> texts;
  std::vector<std::size_t> stales;
  std::vector<std::pair<bool, std::string>> states;
  std::vector<std::pair<std::string, std::vector<std::string>>> conflicts;
  int connected = 0;
  std::function<void(std::size_t, double)> value_hook;  // runs inside on_value (tests of re-entry)

  void on_value(std::size_t slot, double v) override {
    values.emplace_back(slot, v);
    latest[slot] = v;
    if (value_hook) value_hook(slot, v);
  }
  void on_text(std::size_t slot, std::string_view t) override { texts[slot] = std::string(t); }
  void on_stale(std::size_t slot) override { stales.push_back(slot); }
  void on_link_state(bool up, std::string_view why) override { states.emplace_back(up, std::string(why)); }
  void on_connected() override { ++connected; }
  void on_conflict(std::string_view d, const std::vector<std::string>& panels) override {
    conflicts.emplace_back(std::string(d), panels);
  }

  bool has(std::size_t slot, double v) const {
    auto it = latest.find(slot);
    return it != latest.end() && it->second == v;
  }
  int stale_count(std::size_t slot) const {
    int n = 0;
    for (auto s : stales) n += s == slot;
    return n;
  }
  int down_count() const {
    int n = 0;
    for (const auto& s : states) n += !s.first;
    return n;
  }
  std::string last_state() const { return states.empty() ? std::string() : states.back().second; }
};

// Runs the loop until `done` or the timeout; true if `done`.
inline bool run_until(boost::asio::io_context& io, const std::function<bool()>& done,
                      std::chrono::steady_clock::duration timeout = kPatience) {
  return test::run_loop_until(io, done, timeout, std::chrono::milliseconds(5));
}

// Runs the loop for a while (for checks that something does NOT happen in that time).
inline void run_for(boost::asio::io_context& io, std::chrono::steady_clock::duration d) {
  const auto end = std::chrono::steady_clock::now() + d;
  test::run_loop_until(
      io, [&] { return std::chrono::steady_clock::now() >= end; }, d + std::chrono::seconds(1),
      std::chrono::milliseconds(5));
}

inline ShareConfig config_for(std::uint16_t port) {
  ShareConfig c;
  c.broker = {"127.0.0.1", port, false};
  c.min_period = 0;  // tests of coalescing set it
  return c;
}

// A panel's daemon as far as the share link goes.
struct Panel {
  Panel(boost::asio::io_context& io, ShareConfig cfg, const std::string& name, std::vector<SharedDataref> gives,
        std::vector<SharedDataref> takes)
      : link(std::make_unique<MqttLink>(io, std::move(cfg), name, rec)) {
    link->set_datarefs(std::move(gives), std::move(takes));
  }
  Recorder rec;
  std::unique_ptr<MqttLink> link;
};

// Panel a giving `shared` and panel b taking it, both started: connected() waits for both to
// be connected; lamp_delivered() has a's 1 reach b (shared is cockpit/lamp_test), where the
// tests of what then becomes of a value begin.
struct SharePair {
  SharePair(boost::asio::io_context& io, std::uint16_t port,
            const std::vector<SharedDataref>& shared = {"cockpit/lamp_test"})
      : a(io, config_for(port), "a", shared, {}), b(io, config_for(port), "b", {}, shared) {
    a.link->start();
    b.link->start();
  }
  bool connected(boost::asio::io_context& io) {
    return run_until(io, [&] { return a.link->connected() && b.link->connected(); });
  }
  bool lamp_delivered(boost::asio::io_context& io) {
    a.link->publish(0, 1);
    return run_until(io, [&] { return b.rec.has(0, 1); });
  }
  Panel a;
  Panel b;
};

// `client` connected and subscribed to `topic` (a filter: "panelbridge/#" is all of it).
inline ::testing::AssertionResult subscribed(RawClient& client, const std::string& topic) {
  if (!client.connect()) return ::testing::AssertionFailure() << "no connection to the broker";
  if (!client.subscribe(topic)) return ::testing::AssertionFailure() << "no subscription to " << topic;
  return ::testing::AssertionSuccess();
}

// The tests' broker, started (the test skipped where mosquitto is not installed), and their loop.
struct BrokerTest : ::testing::Test {
  void SetUp() override {
    PB_REQUIRE_MOSQUITTO();
    ASSERT_TRUE(broker.start()) << broker.log();
  }
  MosquittoBroker broker;
  boost::asio::io_context io;
};

}  // namespace pb::mqtt::testing
