// One topic per dataref (its index a level of its own), two per panel; one to one both ways.
#include <gtest/gtest.h>

#include "links/mqtt/topics.hpp"

namespace pb::mqtt {
namespace {

using Kind = ParsedTopic::Kind;

TEST(Topics, AnArrayIndexIsALevelOfItsOwn) {
  EXPECT_EQ(dataref_topic("panelbridge", "cockpit/dimmer[2]"), "panelbridge/cockpit/dimmer/[2]");
  EXPECT_EQ(dataref_topic("panelbridge", "cockpit/lamp_test"), "panelbridge/cockpit/lamp_test");
  EXPECT_EQ(dataref_topic("home/cockpit", "a[0]"), "home/cockpit/a/[0]");
}

TEST(Topics, EveryDatarefTopicParsesBackToItsName) {
  for (const char* name : {"cockpit/lamp_test", "cockpit/dimmer[2]", "cockpit/dimmer[0]", "a", "a[10]",
                           "sim/cockpit2/electrical/battery_on[1]", "cockpit/x.y-z_w", "cockpit/$odd"}) {
    const auto topic = dataref_topic("panelbridge", name);
    const auto back = parse_topic("panelbridge", topic);
    ASSERT_TRUE(back) << topic;
    EXPECT_EQ(back->kind, Kind::dataref) << topic;
    EXPECT_EQ(back->name, name) << topic;
  }
}

TEST(Topics, PanelTopicsParseToThePanel) {
  EXPECT_EQ(panel_topic("panelbridge", "overhead", PanelTopic::status), "panelbridge/$panel/overhead/status");
  EXPECT_EQ(panel_topic("panelbridge", "overhead", PanelTopic::gives), "panelbridge/$panel/overhead/gives");
  EXPECT_EQ(every_panel_topic("panelbridge", PanelTopic::status), "panelbridge/$panel/+/status");
  EXPECT_EQ(parse_topic("panelbridge", "panelbridge/$panel/overhead/status"),
            (ParsedTopic{Kind::panel_status, "overhead"}));
  EXPECT_EQ(parse_topic("panelbridge", "panelbridge/$panel/c172-throttle/gives"),
            (ParsedTopic{Kind::panel_gives, "c172-throttle"}));
}

TEST(Topics, TopicsThatAreNoDatarefsAreRefused) {
  std::string why;
  for (const char* topic :
       {"panelbridge", "panelbridge/", "other/cockpit/x", "panelbridgeX/cockpit/x", "panelbridge/cockpit/dimmer[2]",
        "panelbridge/cockpit/dimmer/[02]", "panelbridge/cockpit/dimmer/[x]", "panelbridge/[2]",
        "panelbridge/cockpit//x", "panelbridge/cockpit/x/", "panelbridge/$SYS/broker", "panelbridge/$panel/a",
        "panelbridge/$panel/a/other", "panelbridge/$panel/a b/status", "panelbridge/$panel//status",
        "panelbridge/cockpit/a+b", "panelbridge/cockpit/dimmer/[2]/x"}) {
    why.clear();
    EXPECT_FALSE(parse_topic("panelbridge", topic, &why)) << topic;
    EXPECT_FALSE(why.empty()) << topic;
  }
}

TEST(Topics, APrefixIsLevelsOfPlainCharacters) {
  EXPECT_FALSE(check_prefix("panelbridge"));
  EXPECT_FALSE(check_prefix("home/cockpit-1"));
  EXPECT_TRUE(check_prefix(""));
  EXPECT_TRUE(check_prefix("a/#"));
  EXPECT_TRUE(check_prefix("$SYS"));
  EXPECT_TRUE(check_prefix("/a"));
  EXPECT_TRUE(check_prefix("a//b"));
  EXPECT_TRUE(check_prefix("a b"));
}

TEST(Topics, PanelNamesAreLettersDigitsDashAndUnderscore) {
  EXPECT_FALSE(check_panel_name("c172-throttle_2"));
  EXPECT_TRUE(check_panel_name(""));
  EXPECT_TRUE(check_panel_name("a/b"));
  EXPECT_TRUE(check_panel_name("a+"));
  EXPECT_TRUE(check_panel_name(std::string(65, 'a')));
}

}  // namespace
}  // namespace pb::mqtt
