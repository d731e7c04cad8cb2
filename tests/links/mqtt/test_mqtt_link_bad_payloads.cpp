// Garbage on the share's topics (what a misconfigured Node-RED flow or a typo in mosquitto_pub
// sends): refused, counted, and nothing else changes: the taken value stays fresh and unchanged.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include "share_harness.hpp"

namespace pb::mqtt::testing {
namespace {

struct BadPayloads : BrokerTest {
  void SetUp() override {
    BrokerTest::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    b = std::make_unique<Panel>(io, config_for(broker.port()), "b", std::vector<SharedDataref>{},
                                std::vector<SharedDataref>{"cockpit/knob", {"cockpit/label", ValueKind::text}});
    ASSERT_EQ(b->link->start(), std::nullopt);
    ASSERT_TRUE(run_until(io, [&] { return b->link->connected(); }));
    ASSERT_TRUE(raw.connect());
    ASSERT_TRUE(raw.publish("panelbridge/cockpit/knob", "2"));
    ASSERT_TRUE(raw.publish("panelbridge/cockpit/label", "NAV"));
    ASSERT_TRUE(run_until(io, [&] { return b->rec.has(0, 2) && b->rec.texts[1] == "NAV"; }));
  }
  // Nothing but the counters moved.
  void expect_unchanged() {
    EXPECT_EQ(b->rec.values.size(), 1u);
    EXPECT_TRUE(b->rec.has(0, 2));
    EXPECT_EQ(b->rec.texts[1], "NAV");
    EXPECT_TRUE(b->rec.stales.empty());
    EXPECT_TRUE(b->link->take_info(0).fresh);
    EXPECT_TRUE(b->link->take_info(1).fresh);
    EXPECT_TRUE(b->link->connected());
  }
  std::unique_ptr<Panel> b;
  RawClient raw{broker.port()};
};

TEST_F(BadPayloads, PayloadsThatAreNoNumberAreRefusedAndCounted) {
  for (const char* bad : {"nan", "1e999", "abc", "1.5x", "inf", " 3", "3\n"})
    ASSERT_TRUE(raw.publish("panelbridge/cockpit/knob", bad));
  ASSERT_TRUE(run_until(io, [&] { return b->link->counters().refused_malformed == 7; }))
      << b->link->counters().refused_malformed;
  expect_unchanged();
}

TEST_F(BadPayloads, OversizedPayloadsAreRefusedAndCounted) {
  ASSERT_TRUE(raw.publish("panelbridge/cockpit/knob", std::string(300, '1')));
  ASSERT_TRUE(raw.publish("panelbridge/cockpit/label", std::string(2000, 'x')));
  ASSERT_TRUE(raw.publish("panelbridge/cockpit/label", "\xff\xfe"));
  ASSERT_TRUE(run_until(io, [&] {
    const auto c = b->link->counters();
    return c.refused_oversized == 2 && c.refused_malformed == 1;
  }));
  expect_unchanged();
}

TEST_F(BadPayloads, BadStatusAndGivesMessagesAreRefusedAndChangeNothing) {
  ASSERT_TRUE(raw.publish("panelbridge/$panel/x/status", "maybe"));
  ASSERT_TRUE(raw.publish("panelbridge/$panel/x/gives", "not json"));
  ASSERT_TRUE(raw.publish("panelbridge/$panel/x/gives", R"(["cockpit/+"])"));
  ASSERT_TRUE(run_until(io, [&] { return b->link->counters().refused_malformed == 3; }));
  EXPECT_EQ(b->link->take_info(0).publisher, "");  // none of it was taken for an announcement
  expect_unchanged();
}

TEST_F(BadPayloads, AfterGarbageAGoodValueStillArrives) {
  ASSERT_TRUE(raw.publish("panelbridge/cockpit/knob", "abc"));
  ASSERT_TRUE(raw.publish("panelbridge/cockpit/knob", "2.5"));
  ASSERT_TRUE(run_until(io, [&] { return b->rec.has(0, 2.5); }));
  EXPECT_EQ(b->link->counters().refused_malformed, 1u);
  EXPECT_TRUE(b->rec.stales.empty());
}

}  // namespace
}  // namespace pb::mqtt::testing
