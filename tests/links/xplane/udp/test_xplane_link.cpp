// XPlaneLink against the fake X-Plane on 127.0.0.1: subscriptions, values, DREF, CMND, and
// unsubscribing on removal and on stop.
#include <gtest/gtest.h>

#include "link_harness.hpp"

namespace pb::xplane::testing {
namespace {

class XPlaneLinkTest : public ::testing::Test {
 protected:
  boost::asio::io_context io;
  FakeXPlane sim;
  RecordingListener listener;
};

TEST_F(XPlaneLinkTest, SubscribesAndDeliversValuesUnderTheirSlots) {
  sim.set_value("sim/a", 1.5f);
  sim.set_value("sim/b[2]", -4.0f);
  XPlaneLink link(io, config_for(sim), listener);
  EXPECT_TRUE(link.set_subscriptions({{"sim/a", 10}, {"sim/b[2]", 20}}).empty());
  ASSERT_TRUE(started(link));
  ASSERT_TRUE(run_until(io, [&] { return listener.saw("sim/a", 1.5) && listener.saw("sim/b[2]", -4.0); }));
  EXPECT_TRUE(link.live());
  ASSERT_FALSE(listener.states.empty());
  EXPECT_TRUE(listener.states.front().first);
  EXPECT_NE(listener.states.front().second.find("127.0.0.1"), std::string::npos);
  for (const auto& v : listener.values) EXPECT_EQ(v.slot, v.dataref == "sim/a" ? 0u : 1u);
  auto subs = sim.subscriptions();
  ASSERT_EQ(subs.size(), 2u);
  std::map<std::string, std::int32_t> freq;
  for (auto& [i, s] : subs) freq[s.dataref] = s.freq;
  EXPECT_EQ(freq["sim/a"], 10);
  EXPECT_EQ(freq["sim/b[2]"], 20);
  EXPECT_EQ(link.sim_endpoint(), sim.endpoint());
  const LinkCounters c = link.counters();
  EXPECT_EQ(c.subscribes_sent, 2u);
  EXPECT_GE(c.values_in, 2u);
  EXPECT_EQ(c.dropped_foreign + c.dropped_malformed + c.dropped_truncated + c.dropped_unknown_index, 0u);
}

TEST_F(XPlaneLinkTest, ValueChangesInTheSimReachTheListener) {
  sim.set_value("sim/a", 1);
  XPlaneLink link(io, config_for(sim), listener);
  link.set_subscriptions({{"sim/a", 30}});
  ASSERT_TRUE(started(link));
  ASSERT_TRUE(run_until(io, [&] { return listener.saw("sim/a", 1); }));
  sim.set_value("sim/a", 2);
  EXPECT_TRUE(run_until(io, [&] { return listener.saw("sim/a", 2); }));
}

TEST_F(XPlaneLinkTest, DrefAndCmndAreRecordedBySim) {
  XPlaneLink link(io, config_for(sim), listener);
  link.set_subscriptions({{"sim/a", 30}});
  ASSERT_TRUE(started(link));
  EXPECT_TRUE(link.write_dataref("sim/cockpit/switches/gear_handle_status", 1));
  EXPECT_TRUE(link.send_command("sim/flight_controls/flaps_down"));
  ASSERT_TRUE(run_until(io, [&] { return !sim.drefs().empty() && !sim.commands().empty(); }));
  EXPECT_EQ(sim.drefs()[0].dataref, "sim/cockpit/switches/gear_handle_status");
  EXPECT_EQ(sim.drefs()[0].value, 1.0f);
  EXPECT_EQ(sim.commands(), std::vector<std::string>{"sim/flight_controls/flaps_down"});
  EXPECT_EQ(link.counters().drefs_out, 1u);
  EXPECT_EQ(link.counters().cmnds_out, 1u);
}

TEST_F(XPlaneLinkTest, RapidDrefsAreLimitedAndTheLatestArrivesLast) {
  XPlaneConfig cfg = config_for(sim);
  cfg.dref_min_period = 1.0;  // wide enough that the three writes below fall inside one period
  XPlaneLink link(io, cfg, listener);
  ASSERT_TRUE(started(link));
  ASSERT_TRUE(run_until(io, [&] { return link.sim_endpoint().has_value(); }));
  link.write_dataref("sim/knob", 1);
  link.write_dataref("sim/knob", 2);
  link.write_dataref("sim/knob", 3);
  ASSERT_TRUE(run_until(io, [&] { return sim.drefs().size() >= 2; }));
  auto d = sim.drefs();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].value, 1.0f);
  EXPECT_EQ(d[1].value, 3.0f);
  EXPECT_EQ(link.counters().drefs_held, 2u);
}

TEST_F(XPlaneLinkTest, WritesWithoutSimOrWithBadNamesAreRefusedAndCounted) {
  XPlaneLink link(io, config_for(sim), listener);
  EXPECT_FALSE(link.write_dataref("sim/a", 1));  // not started
  EXPECT_FALSE(link.send_command("sim/c"));
  ASSERT_TRUE(started(link));
  ASSERT_TRUE(run_until(io, [&] { return link.sim_endpoint().has_value(); }));
  EXPECT_FALSE(link.write_dataref(std::string(500, 'x'), 1));
  EXPECT_FALSE(link.send_command(""));
  EXPECT_EQ(link.counters().drefs_dropped, 2u);
}

TEST_F(XPlaneLinkTest, RemovingASubscriptionSendsFrequencyZero) {
  XPlaneLink link(io, config_for(sim), listener);
  link.set_subscriptions({{"sim/a", 30}, {"sim/b", 30}});
  ASSERT_TRUE(started(link));
  ASSERT_TRUE(run_until(io, [&] { return sim.subscriptions().size() == 2; }));
  const std::int32_t b = *index_of(sim, "sim/b");
  EXPECT_TRUE(link.set_subscriptions({{"sim/a", 30}}).empty());
  ASSERT_TRUE(run_until(io, [&] { return sim.subscriptions().size() == 1; }));
  EXPECT_TRUE(index_of(sim, "sim/a"));
  const auto rq = sim.requests();
  EXPECT_TRUE(std::any_of(rq.begin(), rq.end(), [&](const auto& r) { return r.index == b && r.freq == 0; }));
  EXPECT_EQ(link.counters().unsubscribes_sent, 1u);
}

TEST_F(XPlaneLinkTest, StopUnsubscribesEverything) {
  XPlaneLink link(io, config_for(sim), listener);
  link.set_subscriptions({{"sim/a", 30}, {"sim/b", 30}, {"sim/c", 30}});
  ASSERT_TRUE(started(link));
  ASSERT_TRUE(run_until(io, [&] { return sim.subscriptions().size() == 3 && link.live(); }));
  link.stop();
  EXPECT_TRUE(wait_until([&] { return sim.subscriptions().empty(); }));
  EXPECT_EQ(link.counters().unsubscribes_sent, 3u);
  EXPECT_FALSE(link.live());
  EXPECT_FALSE(link.sim_endpoint());
}

TEST_F(XPlaneLinkTest, ManySubscriptionsArriveInBatches) {
  std::vector<Subscription> wanted;
  for (int i = 0; i < 250; ++i) wanted.push_back({"sim/many[" + std::to_string(i) + "]", 5});
  XPlaneLink link(io, config_for(sim), listener);
  link.set_subscriptions(wanted);
  ASSERT_TRUE(started(link));
  ASSERT_TRUE(run_until(io, [&] { return sim.subscriptions().size() == 250; }));
  EXPECT_EQ(link.counters().subscribes_sent, 250u);
  EXPECT_TRUE(run_until(io, [&] { return listener.latest.size() == 250; }));
}

TEST_F(XPlaneLinkTest, BindFailureIsReportedWithThePort) {
  XPlaneLink first(io, config_for(sim), listener);
  ASSERT_TRUE(started(first));
  XPlaneConfig cfg = config_for(sim);
  cfg.local_port = first.local_endpoint()->port();
  XPlaneLink second(io, cfg, listener);
  auto why = second.start();
  ASSERT_TRUE(why);
  EXPECT_NE(why->find(std::to_string(cfg.local_port)), std::string::npos) << *why;
}

}  // namespace
}  // namespace pb::xplane::testing
