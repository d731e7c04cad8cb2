// Which datarefs a share list names, and which names can travel as topics.
#include <gtest/gtest.h>

#include "links/mqtt/share_pattern.hpp"

namespace pb::mqtt {
namespace {

// Whether `pattern` names the dataref `name`.
struct Case {
  const char* pattern;
  const char* name;
  bool matches;
};

const Case kCases[] = {
    // A star matches within one level only.
    {"cockpit/*", "cockpit/lamp_test", true},
    {"cockpit/*", "cockpit/dimmer[2]", true},
    {"cockpit/*", "cockpit/overhead/fan", false},
    {"cockpit/*", "cockpit", false},
    {"cockpit/*/fan", "cockpit/overhead/fan", true},
    {"*/lamp_test", "cockpit/lamp_test", true},
    {"cockpit/lamp_*", "cockpit/lamp_test", true},
    {"cockpit/*_test", "cockpit/lamp_test", true},
    {"cockpit/*_test", "cockpit/lamp_tests", false},
    {"cockpit/*a*b*", "cockpit/xaybz", true},
    {"cockpit/*a*b*", "cockpit/xbya", false},
    // A name without index names every element of its array.
    {"cockpit/dimmer", "cockpit/dimmer", true},
    {"cockpit/dimmer", "cockpit/dimmer[0]", true},
    {"cockpit/dimmer", "cockpit/dimmer[12]", true},
    {"cockpit/dimmer", "cockpit/dimmers[1]", false},
    {"cockpit/dimmer[2]", "cockpit/dimmer[2]", true},
    {"cockpit/dimmer[2]", "cockpit/dimmer[3]", false},
    {"cockpit/dimmer[2]", "cockpit/dimmer", false},
    {"cockpit/dimmer[*]", "cockpit/dimmer[7]", true},
    {"cockpit/dimmer[*]", "cockpit/dimmer", false},
};

class SharePatternMatch : public ::testing::TestWithParam<Case> {};

TEST_P(SharePatternMatch, NamesTheDatarefOrNot) {
  const auto& c = GetParam();
  EXPECT_EQ(matches(c.pattern, c.name), c.matches) << c.pattern << " ~ " << c.name;
}

INSTANTIATE_TEST_SUITE_P(SharePattern, SharePatternMatch, ::testing::ValuesIn(kCases));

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
  for (const char* name : {"cockpit/lamp_test", "cockpit/dimmer[2]", "cockpit/dimmer[0]",
                           "sim/cockpit2/switches/panel_brightness_ratio[3]"})
    EXPECT_FALSE(check_share_name(name, false)) << name;
  for (const char* pattern : {"cockpit/*", "cockpit/dimmer[*]"}) EXPECT_FALSE(check_share_name(pattern, true)) << pattern;
  // Refused as names; cockpit/* and cockpit/dimmer[*] are patterns where a name belongs.
  for (const char* name : {"", "$SYS/x", "/cockpit/x", "cockpit/x/", "cockpit//x", "cockpit/a b", "cockpit/*",
                           "cockpit/dimmer[*]", "cockpit/[2]", "cockpit/dimmer[2]x", "cockpit/dimmer[-1]",
                           "cockpit/dimmer]", "cockpit/dimmer[1][2]"})
    EXPECT_TRUE(check_share_name(name, false)) << name;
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
