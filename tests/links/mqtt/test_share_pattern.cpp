// Which datarefs a share list names, and which names can travel as topics.
#include <gtest/gtest.h>

#include "links/mqtt/share_pattern.hpp"

namespace pb::mqtt {
namespace {

TEST(SharePattern, AStarMatchesWithinOneLevelOnly) {
  EXPECT_TRUE(matches("cockpit/*", "cockpit/lamp_test"));
  EXPECT_TRUE(matches("cockpit/*", "cockpit/dimmer[2]"));
  EXPECT_FALSE(matches("cockpit/*", "cockpit/overhead/fan"));
  EXPECT_FALSE(matches("cockpit/*", "cockpit"));
  EXPECT_TRUE(matches("cockpit/*/fan", "cockpit/overhead/fan"));
  EXPECT_TRUE(matches("*/lamp_test", "cockpit/lamp_test"));
  EXPECT_TRUE(matches("cockpit/lamp_*", "cockpit/lamp_test"));
  EXPECT_TRUE(matches("cockpit/*_test", "cockpit/lamp_test"));
  EXPECT_FALSE(matches("cockpit/*_test", "cockpit/lamp_tests"));
  EXPECT_TRUE(matches("cockpit/*a*b*", "cockpit/xaybz"));
  EXPECT_FALSE(matches("cockpit/*a*b*", "cockpit/xbya"));
}

TEST(SharePattern, ANameWithoutIndexNamesEveryElementOfItsArray) {
  EXPECT_TRUE(matches("cockpit/dimmer", "cockpit/dimmer"));
  EXPECT_TRUE(matches("cockpit/dimmer", "cockpit/dimmer[0]"));
  EXPECT_TRUE(matches("cockpit/dimmer", "cockpit/dimmer[12]"));
  EXPECT_FALSE(matches("cockpit/dimmer", "cockpit/dimmers[1]"));
  EXPECT_TRUE(matches("cockpit/dimmer[2]", "cockpit/dimmer[2]"));
  EXPECT_FALSE(matches("cockpit/dimmer[2]", "cockpit/dimmer[3]"));
  EXPECT_FALSE(matches("cockpit/dimmer[2]", "cockpit/dimmer"));
  EXPECT_TRUE(matches("cockpit/dimmer[*]", "cockpit/dimmer[7]"));
  EXPECT_FALSE(matches("cockpit/dimmer[*]", "cockpit/dimmer"));
}

TEST(SharePattern, MqttWildcardsAreRefusedSayingWhyAndWhatToWrite) {
  auto plus = check_share_name("cockpit/+", true);
  ASSERT_TRUE(plus);
  EXPECT_NE(plus->find("MQTT wildcard"), std::string::npos) << *plus;
  EXPECT_NE(plus->find("'cockpit/*'"), std::string::npos) << *plus;
  auto hash = check_share_name("cockpit/#", true);
  ASSERT_TRUE(hash);
  EXPECT_NE(hash->find("'cockpit/*'"), std::string::npos) << *hash;
  EXPECT_NE(hash->find("cockpit/*/*"), std::string::npos) << *hash;
  auto concrete = check_share_name("cockpit/a+b", false);
  ASSERT_TRUE(concrete);
  EXPECT_NE(concrete->find("rename"), std::string::npos) << *concrete;
}

TEST(SharePattern, NamesThatCannotBeTopicsAreRefused) {
  EXPECT_FALSE(check_share_name("cockpit/lamp_test", false));
  EXPECT_FALSE(check_share_name("cockpit/dimmer[2]", false));
  EXPECT_FALSE(check_share_name("cockpit/dimmer[0]", false));
  EXPECT_FALSE(check_share_name("sim/cockpit2/switches/panel_brightness_ratio[3]", false));
  EXPECT_FALSE(check_share_name("cockpit/*", true));
  EXPECT_FALSE(check_share_name("cockpit/dimmer[*]", true));
  EXPECT_TRUE(check_share_name("", false));
  EXPECT_TRUE(check_share_name("$SYS/x", false));
  EXPECT_TRUE(check_share_name("/cockpit/x", false));
  EXPECT_TRUE(check_share_name("cockpit/x/", false));
  EXPECT_TRUE(check_share_name("cockpit//x", false));
  EXPECT_TRUE(check_share_name("cockpit/a b", false));
  EXPECT_TRUE(check_share_name("cockpit/*", false));  // a pattern where a name belongs
  EXPECT_TRUE(check_share_name("cockpit/dimmer[*]", false));
  EXPECT_TRUE(check_share_name("cockpit/[2]", false));
  EXPECT_TRUE(check_share_name("cockpit/dimmer[2]x", false));
  EXPECT_TRUE(check_share_name("cockpit/dimmer[-1]", false));
  EXPECT_TRUE(check_share_name("cockpit/dimmer]", false));
  EXPECT_TRUE(check_share_name("cockpit/dimmer[1][2]", false));
  EXPECT_TRUE(check_share_name(std::string("cockpit/\xff", 9), false));
  EXPECT_TRUE(check_share_name(std::string(2000, 'a'), false));
}

TEST(SharePattern, AnIndexWithLeadingZerosIsRefusedWithItsCanonicalForm) {
  auto why = check_share_name("cockpit/dimmer[02]", false);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("cockpit/dimmer[2]"), std::string::npos) << *why;
  auto zeros = check_share_name("cockpit/dimmer[00]", false);
  ASSERT_TRUE(zeros);
  EXPECT_NE(zeros->find("cockpit/dimmer[0]"), std::string::npos) << *zeros;
}

}  // namespace
}  // namespace pb::mqtt
