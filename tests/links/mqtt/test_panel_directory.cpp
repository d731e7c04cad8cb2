// Who publishes what this panel takes, and which of its datarefs several panels give.
#include <gtest/gtest.h>

#include "links/mqtt/panel_directory.hpp"

namespace pb::mqtt {
namespace {

using V = std::vector<std::string>;

TEST(PanelDirectory, ATakeNobodyAnnouncesCountsAsOnline) {
  PanelDirectory d;
  d.set_own("b", {}, {"cockpit/x"});
  EXPECT_TRUE(d.publisher_online(0));
  EXPECT_TRUE(d.publishers(0).empty());
}

TEST(PanelDirectory, ATakeFollowsTheStatusOfThePanelThatGivesIt) {
  PanelDirectory d;
  d.set_own("b", {}, {"cockpit/x", "cockpit/y"});
  d.set_gives("a", {"cockpit/x"});
  EXPECT_FALSE(d.publisher_online(0));  // status unknown yet
  EXPECT_EQ(d.publishers(0), V{"a"});
  EXPECT_EQ(d.set_status("a", true), std::vector<std::size_t>{0});
  EXPECT_TRUE(d.publisher_online(0));
  EXPECT_EQ(d.set_status("a", false), std::vector<std::size_t>{0});
  EXPECT_FALSE(d.publisher_online(0));
  EXPECT_TRUE(d.publisher_online(1));  // nobody gives y
  d.set_gives("a", {});
  EXPECT_TRUE(d.publisher_online(0));  // a no longer gives it
}

TEST(PanelDirectory, TwoPanelsGivingOneDatarefAreNamedTogetherOnce) {
  PanelDirectory d;
  d.set_own("a1", {"cockpit/lamp_test"}, {});
  EXPECT_TRUE(d.take_conflicts().empty());
  d.set_gives("a2", {"cockpit/lamp_test", "cockpit/other"});
  auto c = d.take_conflicts();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].dataref, "cockpit/lamp_test");
  EXPECT_EQ(c[0].panels, (V{"a1", "a2"}));
  EXPECT_EQ(d.other_givers(0), V{"a2"});
  d.set_gives("a2", {"cockpit/lamp_test", "cockpit/other"});  // the same again (a reconnect's replay)
  EXPECT_TRUE(d.take_conflicts().empty());
  d.set_gives("a0", {"cockpit/lamp_test"});
  c = d.take_conflicts();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].panels, (V{"a0", "a1", "a2"}));
}

TEST(PanelDirectory, AConflictAmongOthersOnATakeIsNamedToo) {
  PanelDirectory d;
  d.set_own("b", {}, {"cockpit/x"});
  d.set_gives("a1", {"cockpit/x"});
  EXPECT_TRUE(d.take_conflicts().empty());
  d.set_gives("a2", {"cockpit/x"});
  auto c = d.take_conflicts();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].panels, (V{"a1", "a2"}));
  d.set_status("a1", false);
  d.set_status("a2", true);
  EXPECT_TRUE(d.publisher_online(0));  // one of them is online
}

TEST(PanelDirectory, AResolvedConflictIsToldAgainWhenItComesBack) {
  PanelDirectory d;
  d.set_own("a1", {"cockpit/x"}, {});
  d.set_gives("a2", {"cockpit/x"});
  EXPECT_EQ(d.take_conflicts().size(), 1u);
  d.set_gives("a2", {});
  EXPECT_TRUE(d.take_conflicts().empty());
  d.set_gives("a2", {"cockpit/x"});
  EXPECT_EQ(d.take_conflicts().size(), 1u);
}

TEST(PanelDirectory, DatarefsOfNoConcernAreNotReported) {
  PanelDirectory d;
  d.set_own("b", {"mine"}, {"taken"});
  d.set_gives("a1", {"else"});
  d.set_gives("a2", {"else"});
  EXPECT_TRUE(d.take_conflicts().empty());
}

TEST(PanelDirectory, OwnMessagesAreIgnoredAndOthersForgottenOnReconnect) {
  PanelDirectory d;
  d.set_own("b", {}, {"cockpit/x"});
  d.set_gives("b", {"cockpit/x"});
  EXPECT_TRUE(d.publishers(0).empty());
  EXPECT_TRUE(d.set_status("b", false).empty());
  d.set_gives("a", {"cockpit/x"});
  d.forget_others();
  EXPECT_TRUE(d.publishers(0).empty());
  EXPECT_TRUE(d.publisher_online(0));
}

}  // namespace
}  // namespace pb::mqtt
