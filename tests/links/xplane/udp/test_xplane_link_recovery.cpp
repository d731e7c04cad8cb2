// XPlaneLink surviving what real sims do: falling silent, restarting (forgetting every
// subscription), and being found by its beacon.
#include <gtest/gtest.h>

#include <set>

#include "link_harness.hpp"

namespace pb::xplane::testing {
namespace {

std::set<std::int32_t> indices(const FakeXPlane& sim) {
  std::set<std::int32_t> out;
  for (const auto& [i, s] : sim.subscriptions()) out.insert(i);
  return out;
}

TEST(XPlaneLinkRecovery, SilenceMakesItStaleThenResubscribesAndRecovers) {
  boost::asio::io_context io;
  FakeXPlane sim;
  RecordingListener listener;
  sim.set_value("sim/a", 7);
  XPlaneLink link(io, config_for(sim, 0.3), listener);
  ASSERT_TRUE(started(link, {{"sim/a", 30}}));
  ASSERT_TRUE(run_until(io, [&] { return link.live(); }));
  sim.pause_data(true);
  ASSERT_TRUE(run_until(io, [&] { return listener.stale_count() == 1; }));
  EXPECT_FALSE(link.live());
  EXPECT_NE(listener.states.back().second.find("no data"), std::string::npos) << listener.states.back().second;
  EXPECT_GE(link.counters().resubscribes, 2u);  // the first subscribe, then at least one more
  sim.set_value("sim/a", 8);
  sim.pause_data(false);
  ASSERT_TRUE(run_until(io, [&] { return listener.live_count() == 2 && listener.saw("sim/a", 8); }));
  EXPECT_TRUE(link.live());
  // The old index was unsubscribed: the sim serves exactly one subscription.
  EXPECT_TRUE(run_until(io, [&] { return sim.subscriptions().size() == 1; }));
}

TEST(XPlaneLinkRecovery, SimRestartWithNewIndicesIsSurvived) {
  boost::asio::io_context io;
  FakeXPlane sim;
  RecordingListener listener;
  sim.set_value("sim/a", 1);
  XPlaneLink link(io, config_for(sim, 0.3), listener);
  ASSERT_TRUE(started(link, {{"sim/a", 30}, {"sim/b", 30}}));
  ASSERT_TRUE(run_until(io, [&] { return listener.saw("sim/a", 1) && sim.subscriptions().size() == 2; }));
  const auto before = indices(sim);
  sim.restart();  // forgets every subscription
  sim.set_value("sim/a", 2);
  ASSERT_TRUE(run_until(io, [&] { return listener.saw("sim/a", 2) && sim.subscriptions().size() == 2; }));
  const auto after = indices(sim);
  for (auto i : after) EXPECT_FALSE(before.count(i)) << "index " << i << " reused";
  EXPECT_TRUE(link.live());
  EXPECT_EQ(listener.live_count(), 2);
}

TEST(XPlaneLinkRecovery, DataForAnIndexFromBeforeTheRestartIsIgnored) {
  boost::asio::io_context io;
  FakeXPlane sim;
  RecordingListener listener;
  XPlaneLink link(io, config_for(sim, 0.3), listener);
  ASSERT_TRUE(started(link, {{"sim/a", 30}}));
  ASSERT_TRUE(run_until(io, [&] { return link.live(); }));
  const std::int32_t old_index = *index_of(sim, "sim/a");
  sim.restart();
  ASSERT_TRUE(run_until(io, [&] { return listener.live_count() == 2; }));
  sim.pause_data(true);
  const auto dropped = link.counters().dropped_unknown_index;
  sim.send_to_client(wire::encode_rref_response(std::vector<wire::RrefPair>{{old_index, 555.0f}}));
  ASSERT_TRUE(run_until(io, [&] { return link.counters().dropped_unknown_index == dropped + 1; }));
  EXPECT_FALSE(listener.ever(555.0));
}

// A master sim that sends beacons (to a port of its own).
FakeOptions beaconing() {
  FakeOptions o;
  o.beacon_port = free_udp_port();
  return o;
}

XPlaneConfig auto_config(std::uint16_t beacon_port) {
  XPlaneConfig c;
  c.host = "auto";
  c.beacon_port = beacon_port;
  c.beacon_silence = 1;
  c.stale_after = 60;  // recovery below must come from the beacon, not from silence
  c.dref_min_period = 0;
  return c;
}

TEST(XPlaneLinkRecovery, HostAutoFindsTheMasterByItsBeacon) {
  boost::asio::io_context io;
  const FakeOptions o = beaconing();
  FakeXPlane sim(o);
  RecordingListener listener;
  sim.set_value("sim/a", 3);
  XPlaneLink link(io, auto_config(o.beacon_port), listener);
  ASSERT_TRUE(started(link, {{"sim/a", 30}}));
  ASSERT_TRUE(run_until(io, [&] { return listener.saw("sim/a", 3); }));
  EXPECT_EQ(link.sim_endpoint(), sim.endpoint());
  EXPECT_GE(link.counters().beacons_in, 1u);
}

TEST(XPlaneLinkRecovery, RestartSeenInTheBeaconResubscribesAtOnce) {
  boost::asio::io_context io;
  const FakeOptions o = beaconing();
  FakeXPlane sim(o);
  RecordingListener listener;
  sim.set_value("sim/a", 1);
  XPlaneLink link(io, auto_config(o.beacon_port), listener);
  ASSERT_TRUE(started(link, {{"sim/a", 30}}));
  ASSERT_TRUE(run_until(io, [&] { return listener.saw("sim/a", 1); }));
  const auto resubscribes = link.counters().resubscribes;
  sim.restart();  // new RakNet port in the next beacon
  sim.set_value("sim/a", 2);
  // stale_after is 60 s: only the beacon can bring this back within the wait.
  ASSERT_TRUE(run_until(io, [&] { return listener.saw("sim/a", 2); }));
  EXPECT_EQ(link.counters().resubscribes, resubscribes + 1);
}

TEST(XPlaneLinkRecovery, BeaconsResumingAfterSilenceResubscribe) {
  boost::asio::io_context io;
  const FakeOptions o = beaconing();
  FakeXPlane sim(o);
  RecordingListener listener;
  XPlaneLink link(io, auto_config(o.beacon_port), listener);  // beacon_silence: 1 s
  ASSERT_TRUE(started(link, {{"sim/a", 30}}));
  ASSERT_TRUE(run_until(io, [&] { return link.live(); }));
  const auto resubscribes = link.counters().resubscribes;
  const std::int32_t old_index = *index_of(sim, "sim/a");
  sim.pause_beacons(true);  // the sim itself keeps running and serving
  const auto beacons = link.counters().beacons_in;
  // Wait out more than beacon_silence with the loop running (no beacon may arrive meanwhile).
  const auto quiet_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
  run_until(io, [&] { return std::chrono::steady_clock::now() > quiet_until; });
  EXPECT_LE(link.counters().beacons_in, beacons + 1);  // at most one that was already in flight
  sim.pause_beacons(false);
  ASSERT_TRUE(run_until(io, [&] { return link.counters().resubscribes == resubscribes + 1; }));
  // Resubscribed under a new index, and the old one given up: still exactly one subscription.
  ASSERT_TRUE(run_until(io, [&] {
    const auto now_index = index_of(sim, "sim/a");
    return sim.subscriptions().size() == 1 && now_index && *now_index != old_index;
  }));
  EXPECT_TRUE(link.live());
}

TEST(XPlaneLinkRecovery, HostNameIsResolved) {
  boost::asio::io_context io;
  FakeXPlane sim;
  RecordingListener listener;
  sim.set_value("sim/a", 4);
  XPlaneConfig cfg = config_for(sim);
  cfg.host = "localhost";
  XPlaneLink link(io, cfg, listener);
  ASSERT_TRUE(started(link, {{"sim/a", 30}}));
  ASSERT_TRUE(run_until(io, [&] { return listener.saw("sim/a", 4); }));
  EXPECT_EQ(link.sim_endpoint(), sim.endpoint());
}

TEST(XPlaneLinkRecovery, BeaconsOfANonMasterAreIgnored) {
  boost::asio::io_context io;
  FakeOptions o;
  o.beacon_port = free_udp_port();
  o.role = 2;  // external visual
  FakeXPlane sim(o);
  RecordingListener listener;
  XPlaneLink link(io, auto_config(o.beacon_port), listener);
  ASSERT_TRUE(started(link, {{"sim/a", 30}}));
  ASSERT_TRUE(run_until(io, [&] { return link.counters().beacons_in >= 3; }));
  EXPECT_FALSE(link.sim_endpoint());
  EXPECT_TRUE(sim.requests().empty());
}

}  // namespace
}  // namespace pb::xplane::testing
