// MqttLink under load and over time: a 1 kHz axis coalesced to 1/min_period on the wire, a
// thousand datarefs at 30 Hz with none lost, stale_after kept alive by confirmations at rest and
// ended by silence.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "share_harness.hpp"

namespace pb::mqtt::testing {
namespace {

using namespace std::chrono_literals;

using Load = BrokerTest;

TEST_F(Load, AOneKilohertzStreamIsCoalescedToOneMessagePerMinPeriod) {
  RawClient wire(broker.port());
  ASSERT_TRUE(subscribed(wire, "panelbridge/cockpit/throttle"));
  ShareConfig cfg = config_for(broker.port());
  cfg.min_period = 0.1;
  Panel a(io, cfg, "a", {"cockpit/throttle"}, {});
  a.link->start();
  ASSERT_TRUE(run_until(io, [&] { return a.link->connected(); }));
  // 1 kHz for 2 s from a timer on the same loop, as an axis input would.
  boost::asio::steady_timer tick(io);
  int sent = 0;
  const int total = 2000;
  const auto began = std::chrono::steady_clock::now();
  std::function<void()> next = [&] {
    a.link->publish(0, ++sent);
    if (sent == total) return;
    tick.expires_at(began + sent * 1ms);
    tick.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) next();
    });
  };
  next();
  ASSERT_TRUE(run_until(
      io, [&] { return sent == total; }, 60s));
  const auto ended = std::chrono::steady_clock::now();
  // The latest value always goes out last.
  ASSERT_TRUE(run_until(io, [&] {
    const auto last = wire.last("panelbridge/cockpit/throttle");
    return last && last->payload == std::to_string(total);
  })) << "the last value never arrived";
  const auto msgs = wire.on("panelbridge/cockpit/throttle");
  std::size_t values = 0;
  for (const auto& m : msgs) values += !m.payload.empty();  // the announcement's empty one aside
  const double seconds = std::chrono::duration<double>(ended - began).count();
  EXPECT_LE(static_cast<double>(values), seconds / cfg.min_period + 2) << values << " messages in " << seconds << " s";
  EXPECT_GE(values, 5u);
  EXPECT_GE(a.link->counters().coalesced, static_cast<std::uint64_t>(total) / 2);
}

TEST_F(Load, AThousandDatarefsAtThirtyHertzAllArrive) {
  constexpr int kCount = 1000;
  constexpr int kRounds = 30;
  std::vector<SharedDataref> names;
  for (int i = 0; i < kCount; ++i) names.emplace_back("cockpit/bulk/v" + std::to_string(i));
  ShareConfig cfg = config_for(broker.port());
  cfg.min_period = 0.05;
  cfg.stale_after = 3;  // the confirmations resend what a full queue at the broker may have dropped
  Panel a(io, cfg, "a", names, {});
  Panel b(io, cfg, "b", {}, names);
  a.link->start();
  b.link->start();
  ASSERT_TRUE(run_until(io, [&] { return a.link->connected() && b.link->connected(); }));
  boost::asio::steady_timer tick(io);
  int round = 0;
  const auto began = std::chrono::steady_clock::now();
  std::function<void()> next = [&] {
    ++round;
    for (int i = 0; i < kCount; ++i) a.link->publish(i, round * 10000 + i);
    if (round == kRounds) return;
    tick.expires_at(began + round * 33ms);
    tick.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) next();
    });
  };
  next();
  auto all_final = [&] {
    if (round != kRounds) return false;
    for (int i = 0; i < kCount; ++i)
      if (!b.rec.has(i, kRounds * 10000 + i)) return false;
    return true;
  };
  ASSERT_TRUE(run_until(io, all_final, 90s)) << "received " << b.link->counters().received;
  for (int i = 0; i < kCount; ++i) EXPECT_TRUE(b.link->take_info(i).fresh) << i;
  EXPECT_TRUE(b.rec.stales.empty());
}

TEST_F(Load, ConfirmationsKeepAValueAtRestFreshAndSilenceMakesItStale) {
  RawClient wire(broker.port());
  ASSERT_TRUE(subscribed(wire, "panelbridge/cockpit/lamp_test"));
  ShareConfig cfg = config_for(broker.port());
  cfg.stale_after = 1.5;
  Panel a(io, cfg, "a", {"cockpit/lamp_test"}, {});
  Panel b(io, cfg, "b", {}, {"cockpit/lamp_test", "cockpit/anon"});
  a.link->start();
  b.link->start();
  a.link->publish(0, 1);  // once; never changed again
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(0, 1); }));
  // Over more than three stale_after periods the value is re-sent (same value) often enough.
  // (On the wire: the announcement's empty payload, the value, then the same "1" again and again.)
  ASSERT_TRUE(run_until(
      io, [&] { return wire.on("panelbridge/cockpit/lamp_test").size() >= 14; }, 30s));
  EXPECT_GE(a.link->counters().confirmations, 12u);
  EXPECT_TRUE(b.rec.stales.empty()) << "went stale while a confirmed it";
  EXPECT_TRUE(b.link->take_info(0).fresh);
  // A publisher that does not confirm (mosquitto_pub): stale after stale_after.
  RawClient once(broker.port());
  ASSERT_TRUE(once.connect());
  ASSERT_TRUE(once.publish("panelbridge/cockpit/anon", "4"));
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(1, 4); }));
  const auto fresh_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(run_until(io, [&] { return b.rec.stale_count(1) == 1; }));
  EXPECT_GE(std::chrono::steady_clock::now() - fresh_at, 1s);  // not before its time (less slack)
  EXPECT_EQ(b.rec.stale_count(0), 0);
}

}  // namespace
}  // namespace pb::mqtt::testing
