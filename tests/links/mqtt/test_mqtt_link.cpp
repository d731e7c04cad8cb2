// MqttLink between two panels on a real broker: values given and taken, the wire's topics and
// payloads, retained values, withdrawal, a clean stop, no echo, conflicts, and a listener that
// stops or destroys the link from inside a callback.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <cmath>

#include "share_harness.hpp"

namespace pb::mqtt::testing {
namespace {

using LinkTest = BrokerTest;

TEST_F(LinkTest, AValueGivenByOnePanelReachesTheOtherFreshWithItsPublisherNamed) {
  Panel a(io, config_for(broker.port()), "a", {"cockpit/lamp_test", "cockpit/dimmer[2]"}, {});
  Panel b(io, config_for(broker.port()), "b", {}, {"cockpit/lamp_test", "cockpit/dimmer[2]"});
  ASSERT_EQ(a.link->start(), std::nullopt);
  ASSERT_EQ(b.link->start(), std::nullopt);
  ASSERT_TRUE(run_until(io, [&] { return a.link->connected() && b.link->connected(); })) << b.link->state_text();
  EXPECT_EQ(b.link->state_text(), "connected to 127.0.0.1:" + std::to_string(broker.port()));
  EXPECT_EQ(b.rec.states.back(), (std::pair<bool, std::string>{true, b.link->state_text()}));
  EXPECT_EQ(b.rec.connected, 1);
  EXPECT_TRUE(a.link->publish(0, 1));
  EXPECT_TRUE(a.link->publish(1, 0.5));
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(0, 1) && b.rec.has(1, 0.5); }));
  EXPECT_EQ(b.link->take_info(0).publisher, "a");
  EXPECT_TRUE(b.link->take_info(1).fresh);
  EXPECT_TRUE(b.rec.stales.empty());
  // The announcement cleared both topics (nothing fresh yet), then the two values.
  EXPECT_EQ(a.link->counters().withdrawals, 2u);
  EXPECT_EQ(a.link->counters().published, 4u);
  EXPECT_GE(b.link->counters().received, 2u);
  EXPECT_EQ(a.link->client_id(), "panelbridge-a");
}

TEST_F(LinkTest, TheWireCarriesStatusGivesAndValuesAsText) {
  RawClient raw(broker.port());
  ASSERT_TRUE(subscribed(raw, "panelbridge/#"));
  Panel a(io, config_for(broker.port()), "a", {"cockpit/lamp_test", {"cockpit/com1", ValueKind::text}}, {});
  ASSERT_EQ(a.link->start(), std::nullopt);
  ASSERT_TRUE(run_until(io, [&] { return a.link->connected(); }));
  a.link->publish(0, -3.25);
  a.link->publish_text(1, "118.500");
  // (The announcement's empty payloads came first: nothing was fresh yet.)
  ASSERT_TRUE(run_until(io, [&] {
    return raw.saw("panelbridge/cockpit/lamp_test", "-3.25") && raw.saw("panelbridge/cockpit/com1", "118.500");
  }));
  EXPECT_EQ(raw.last("panelbridge/$panel/a/status")->payload, "online");
  EXPECT_EQ(raw.last("panelbridge/$panel/a/gives")->payload, R"(["cockpit/lamp_test","cockpit/com1"])");
  EXPECT_EQ(raw.last("panelbridge/cockpit/com1")->payload, "118.500");
  a.link->stop();
  ASSERT_TRUE(raw.wait_for([](const auto& ms) {
    return !ms.empty() && ms.back().topic == "panelbridge/$panel/a/status" && ms.back().payload == "offline";
  })) << "a clean stop publishes offline itself";
  // Retained: a client that comes later finds the status, the list and the values.
  RawClient late(broker.port());
  ASSERT_TRUE(subscribed(late, "panelbridge/#"));
  ASSERT_TRUE(late.sync());
  ASSERT_TRUE(late.last("panelbridge/$panel/a/status"));
  EXPECT_EQ(late.last("panelbridge/$panel/a/status")->payload, "offline");
  EXPECT_TRUE(late.last("panelbridge/$panel/a/status")->retain);
  EXPECT_EQ(late.last("panelbridge/cockpit/lamp_test")->payload, "-3.25");
}

TEST_F(LinkTest, AnArrayElementTravelsOnItsIndexLevel) {
  RawClient raw(broker.port());
  ASSERT_TRUE(subscribed(raw, "panelbridge/cockpit/dimmer/#"));
  Panel a(io, config_for(broker.port()), "a", {"cockpit/dimmer[2]"}, {});
  a.link->publish(0, 0.75);  // before start: kept, sent on connect
  ASSERT_EQ(a.link->start(), std::nullopt);
  ASSERT_TRUE(run_until(io, [&] {
    auto m = raw.last("panelbridge/cockpit/dimmer/[2]");
    return m && m->payload == "0.75";
  }));
}

TEST_F(LinkTest, ARetainedValueReachesAPanelStartedLater) {
  Panel a(io, config_for(broker.port()), "a", {"cockpit/lamp_test"}, {});
  ASSERT_EQ(a.link->start(), std::nullopt);
  a.link->publish(0, 3);
  RawClient raw(broker.port());
  ASSERT_TRUE(subscribed(raw, "panelbridge/cockpit/lamp_test"));
  ASSERT_TRUE(run_until(io, [&] {
    auto m = raw.last("panelbridge/cockpit/lamp_test");
    return m && m->payload == "3";
  }));
  Panel b(io, config_for(broker.port()), "b", {}, {"cockpit/lamp_test"});
  ASSERT_EQ(b.link->start(), std::nullopt);
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(0, 3); }));
  EXPECT_TRUE(b.link->take_info(0).fresh);
  EXPECT_EQ(b.link->take_info(0).publisher, "a");
}

TEST_F(LinkTest, ACleanStopMakesWhatItGaveStaleOnce) {
  SharePair share(io, broker.port());
  ASSERT_TRUE(share.lamp_delivered(io));
  auto& [a, b] = share;
  a.link->stop();
  EXPECT_EQ(a.link->state_text(), "stopped");
  ASSERT_TRUE(run_until(io, [&] { return b.rec.stale_count(0) == 1; }));
  EXPECT_FALSE(b.link->take_info(0).fresh);
  EXPECT_TRUE(b.link->connected());  // the broker is still there: only a's values went stale
}

TEST_F(LinkTest, WithdrawMakesTheValueStaleAndDeletesTheRetainedCopy) {
  SharePair share(io, broker.port());
  ASSERT_TRUE(share.lamp_delivered(io));
  auto& [a, b] = share;
  a.link->withdraw(0);
  ASSERT_TRUE(run_until(io, [&] { return b.rec.stale_count(0) == 1; }));
  EXPECT_GE(a.link->counters().withdrawals, 1u);
  RawClient late(broker.port());
  ASSERT_TRUE(subscribed(late, "panelbridge/cockpit/lamp_test"));
  ASSERT_TRUE(late.sync());  // a retained copy would have come before this
  EXPECT_FALSE(late.last("panelbridge/cockpit/lamp_test")) << late.last("panelbridge/cockpit/lamp_test")->payload;
  a.link->publish(0, 2);  // and a new value makes it fresh again
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(0, 2) && b.link->take_info(0).fresh; }));
}

TEST_F(LinkTest, APanelNeverTakesWhatItGivesNorHearsItself) {
  // The same section on every panel: both lists name both datarefs.
  Panel a(io, config_for(broker.port()), "a", {"cockpit/lamp_test"}, {"cockpit/lamp_test", "cockpit/dimmer"});
  Panel b(io, config_for(broker.port()), "b", {"cockpit/dimmer"}, {"cockpit/lamp_test", "cockpit/dimmer"});
  a.link->start();
  b.link->start();
  ASSERT_TRUE(run_until(io, [&] { return a.link->connected() && b.link->connected(); }));
  a.link->publish(0, 1);
  b.link->publish(0, 0.25);
  ASSERT_TRUE(run_until(io, [&] { return a.rec.has(1, 0.25) && b.rec.has(0, 1); }));
  for (const auto& [slot, v] : a.rec.values) EXPECT_EQ(slot, 1u) << "a heard its own cockpit/lamp_test";
  for (const auto& [slot, v] : b.rec.values) EXPECT_EQ(slot, 0u) << "b heard its own cockpit/dimmer";
  EXPECT_TRUE(a.rec.conflicts.empty());
  EXPECT_TRUE(b.rec.conflicts.empty());
}

TEST_F(LinkTest, AValueNobodyAnnouncesIsFreshWhileTheBrokerIsThere) {
  Panel b(io, config_for(broker.port()), "b", {}, {"cockpit/knob", {"cockpit/label", ValueKind::text}});
  b.link->start();
  ASSERT_TRUE(run_until(io, [&] { return b.link->connected(); }));
  RawClient node_red(broker.port());
  ASSERT_TRUE(node_red.connect());
  ASSERT_TRUE(node_red.publish("panelbridge/cockpit/knob", "7"));
  ASSERT_TRUE(node_red.publish("panelbridge/cockpit/label", "OVERHEAD"));
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(0, 7) && b.rec.texts[1] == "OVERHEAD"; }));
  EXPECT_EQ(b.link->take_info(0).publisher, "");
  EXPECT_TRUE(b.link->take_info(0).fresh);
  // An unchanged value renews freshness without another call.
  ASSERT_TRUE(node_red.publish("panelbridge/cockpit/knob", "7"));
  ASSERT_TRUE(run_until(io, [&] { return b.link->counters().received >= 3; }));
  EXPECT_EQ(b.rec.values.size(), 1u);
}

TEST_F(LinkTest, TwoPanelsGivingOneDatarefAreBothNamed) {
  Panel a1(io, config_for(broker.port()), "a1", {"cockpit/lamp_test"}, {});
  Panel a2(io, config_for(broker.port()), "a2", {"cockpit/lamp_test"}, {});
  Panel b(io, config_for(broker.port()), "b", {}, {"cockpit/lamp_test"});
  a1.link->start();
  a2.link->start();
  b.link->start();
  const std::vector<std::string> both{"a1", "a2"};
  auto named = [&](const Recorder& r) {
    for (const auto& [d, panels] : r.conflicts)
      if (d == "cockpit/lamp_test" && panels == both) return true;
    return false;
  };
  ASSERT_TRUE(run_until(io, [&] { return named(a1.rec) && named(a2.rec) && named(b.rec); }));
  EXPECT_EQ(a1.link->also_given_by(0), std::vector<std::string>{"a2"});
  EXPECT_EQ(b.link->take_info(0).publisher, "a1, a2");
  EXPECT_EQ(a1.rec.conflicts.size(), 1u);  // told once
}

TEST_F(LinkTest, StoppingFromInsideACallbackEndsTheCallbacksAndTheLinkCanStartAgain) {
  SharePair pair(io, broker.port(), {"cockpit/a", "cockpit/b"});
  ASSERT_TRUE(pair.connected(io));
  auto& [a, b] = pair;
  b.rec.value_hook = [&](std::size_t, double) { b.link->stop(); };
  a.link->publish(0, 1);
  a.link->publish(1, 2);  // most likely in the same read as the first
  ASSERT_TRUE(run_until(io, [&] { return !b.rec.values.empty(); }));
  RawClient raw(broker.port());
  ASSERT_TRUE(subscribed(raw, "panelbridge/$panel/b/status"));
  ASSERT_TRUE(raw.wait_for([](const auto& ms) {
    return !ms.empty() && ms.back().topic == "panelbridge/$panel/b/status" && ms.back().payload == "offline";
  })) << "stop() inside the callback still said offline";
  a.link->publish(0, 3);
  a.link->publish(1, 4);
  run_for(io, std::chrono::milliseconds(300));
  EXPECT_EQ(b.rec.values.size(), 1u) << "called after stop()";
  EXPECT_TRUE(b.rec.stales.empty()) << "called after stop()";
  b.rec.value_hook = nullptr;
  ASSERT_EQ(b.link->start(), std::nullopt);
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(0, 3) && b.rec.has(1, 4); }));
  EXPECT_EQ(b.rec.connected, 2);
}

TEST_F(LinkTest, DestroyingTheLinkInsideACallbackIsSafe) {
  SharePair pair(io, broker.port(), {"cockpit/a", "cockpit/b"});
  ASSERT_TRUE(pair.connected(io));
  auto& [a, b] = pair;
  b.rec.value_hook = [&](std::size_t, double) { b.link.reset(); };
  a.link->publish(0, 1);
  a.link->publish(1, 2);
  ASSERT_TRUE(run_until(io, [&] { return !b.link; }));
  a.link->publish(0, 5);
  run_for(io, std::chrono::milliseconds(300));  // the loop goes on (and ASan watches the link's memory)
  EXPECT_EQ(b.rec.values.size(), 1u);
  EXPECT_TRUE(a.link->connected());
}

TEST_F(LinkTest, WhatCannotTravelIsRefusedAtTheCall) {
  Panel a(io, config_for(broker.port()), "a", {}, {});
  const auto rejected = a.link->set_datarefs({"cockpit/ok", "cockpit/+", {"cockpit/t", ValueKind::text}}, {"a b"});
  ASSERT_EQ(rejected.size(), 2u);
  EXPECT_NE(rejected[0].find("cockpit/+: "), std::string::npos) << rejected[0];
  EXPECT_NE(rejected[1].find("a b: "), std::string::npos) << rejected[1];
  EXPECT_TRUE(a.link->publish(0, 1));
  EXPECT_FALSE(a.link->publish(1, 1));  // left out
  EXPECT_FALSE(a.link->publish(7, 1));  // no such slot
  EXPECT_FALSE(a.link->publish(0, std::nan("")));
  EXPECT_FALSE(a.link->publish(0, INFINITY));
  EXPECT_FALSE(a.link->publish_text(2, ""));  // empty means withdrawn
  EXPECT_FALSE(a.link->publish_text(2, std::string(2000, 'x')));
  EXPECT_FALSE(a.link->publish_text(2, "\xff"));
  EXPECT_TRUE(a.link->publish_text(2, "ok"));
}

TEST_F(LinkTest, ChangedListsAreAnnouncedAndSubscribedWhileConnected) {
  Panel a(io, config_for(broker.port()), "a", {"cockpit/x"}, {});
  Panel b(io, config_for(broker.port()), "b", {}, {"cockpit/x"});
  a.link->start();
  b.link->start();
  a.link->publish(0, 1);
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(0, 1); }));
  a.link->set_datarefs({"cockpit/x", "cockpit/y"}, {});  // a reload that gives one more
  b.link->set_datarefs({}, {"cockpit/x", "cockpit/y"});
  a.link->publish(1, 2);
  ASSERT_TRUE(run_until(io, [&] { return b.rec.has(1, 2) && b.link->take_info(1).publisher == "a"; }));
  EXPECT_TRUE(b.link->take_info(0).fresh);  // kept across the change
  a.link->set_datarefs({"cockpit/y"}, {});  // no longer gives x: its retained value is withdrawn
  ASSERT_TRUE(run_until(io, [&] { return b.rec.stale_count(0) == 1; }));
}

}  // namespace
}  // namespace pb::mqtt::testing
