// A panel that reads nothing from the sim (a throttle quadrant only writes) still needs a sign of
// X-Plane: the link subscribes a heartbeat of its own, goes live on its answers, keeps it to
// itself, and gives it up as soon as the panel reads something. Against the fake X-Plane.
#include <gtest/gtest.h>

#include "link_harness.hpp"

namespace pb::xplane::testing {
namespace {

constexpr const char* kHeartbeat = "sim/time/total_running_time_sec";

struct ResubscribeListener : RecordingListener {
  int resubscribed = 0;
  void on_resubscribed() override { ++resubscribed; }
};

TEST(XPlaneLinkHeartbeat, ANothingReadingLinkGoesLiveOnItsOwnDatarefAndTellsNobody) {
  boost::asio::io_context io;
  FakeXPlane sim;
  ResubscribeListener listener;
  XPlaneLink link(io, config_for(sim, 2), listener);
  EXPECT_TRUE(link.heartbeat());
  ASSERT_TRUE(started(link));
  ASSERT_TRUE(run_until(io, [&] { return link.live(); })) << "never live without a dataref of the panel's";
  const auto subs = sim.subscriptions();
  ASSERT_EQ(subs.size(), 1u);
  EXPECT_EQ(subs.begin()->second.dataref, kHeartbeat);
  EXPECT_EQ(subs.begin()->second.freq, 2);  // four answers per stale_after of 2 s
  EXPECT_TRUE(listener.values.empty()) << "the heartbeat is the link's, not the panel's";
  ASSERT_EQ(listener.live_count(), 1);
  EXPECT_GE(listener.resubscribed, 1) << "the moment to send the panel's own values";
}

TEST(XPlaneLinkHeartbeat, ItsSilenceMakesTheLinkStale) {
  boost::asio::io_context io;
  FakeXPlane sim;
  RecordingListener listener;
  XPlaneLink link(io, config_for(sim, 0.5), listener);
  ASSERT_TRUE(started(link));
  ASSERT_TRUE(run_until(io, [&] { return link.live(); }));
  sim.pause_data(true);
  ASSERT_TRUE(run_until(io, [&] { return listener.stale_count() == 1; }));
  EXPECT_FALSE(link.live());
  sim.pause_data(false);
  EXPECT_TRUE(run_until(io, [&] { return link.live(); })) << "live again when X-Plane answers";
}

TEST(XPlaneLinkHeartbeat, GivenUpWhenThePanelReadsADatarefAndTakenAgainWhenItReadsNone) {
  boost::asio::io_context io;
  FakeXPlane sim;
  sim.set_value("sim/a", 3);
  RecordingListener listener;
  XPlaneLink link(io, config_for(sim), listener);
  ASSERT_TRUE(started(link));
  ASSERT_TRUE(run_until(io, [&] { return link.live(); }));
  EXPECT_TRUE(link.set_subscriptions({{"sim/a", 30}}).empty());
  EXPECT_FALSE(link.heartbeat());
  ASSERT_TRUE(run_until(io, [&] {
    const auto subs = sim.subscriptions();
    return subs.size() == 1 && subs.begin()->second.dataref == "sim/a" && listener.saw("sim/a", 3);
  }));
  for (const auto& v : listener.values) EXPECT_EQ(v.slot, 0u);
  link.set_subscriptions({});
  EXPECT_TRUE(link.heartbeat());
  ASSERT_TRUE(run_until(io, [&] {
    const auto subs = sim.subscriptions();
    return subs.size() == 1 && subs.begin()->second.dataref == kHeartbeat;
  }));
  EXPECT_TRUE(link.live());
  link.stop();
  EXPECT_TRUE(wait_until([&] { return sim.subscriptions().empty(); })) << "the heartbeat is unsubscribed at stop";
}

}  // namespace
}  // namespace pb::xplane::testing
