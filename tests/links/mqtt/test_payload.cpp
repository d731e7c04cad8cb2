// Values as text: shortest exact numbers, read back strictly; text values; status; the gives list.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>

#include "links/mqtt/gives_payload.hpp"
#include "links/mqtt/payload.hpp"

namespace pb::mqtt {
namespace {

TEST(Payload, NumbersAreWrittenShortestAndExact) {
  for (const auto& [value, text] : {std::pair{0.5, "0.5"}, {1.0, "1"}, {-3.25, "-3.25"}, {0.1, "0.1"}, {1e21, "1e+21"}})
    EXPECT_EQ(number_payload(value), text);
  for (double v : {0.1, 1.0 / 3, -2.5e-300, 123456.789, std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::denorm_min(), -0.0}) {
    double back = 1;
    ASSERT_EQ(parse_number_payload(number_payload(v), &back), Refusal::none) << number_payload(v);
    EXPECT_EQ(back, v) << number_payload(v);
    EXPECT_EQ(std::signbit(back), std::signbit(v));
  }
}

TEST(Payload, NumbersAreReadStrictly) {
  double v = 0;
  EXPECT_EQ(parse_number_payload("2400", &v), Refusal::none);
  EXPECT_EQ(v, 2400);
  EXPECT_EQ(parse_number_payload("1e-3", &v), Refusal::none);
  EXPECT_EQ(v, 0.001);
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity", "1e999", "", "abc", "1.5x", " 1", "1 ", "1\n", "+1",
                          "0x10", "1,5", "--1", "true"}) {
    v = 42;
    EXPECT_EQ(parse_number_payload(bad, &v), Refusal::malformed) << "'" << bad << "'";
    EXPECT_EQ(v, 42) << "'" << bad << "' changed the value";
  }
}

TEST(Payload, OversizedPayloadsAreRefusedAsSuch) {
  double v = 0;
  const std::string zeros(kMaxNumberPayload - 1, '0');
  EXPECT_EQ(parse_number_payload("1" + zeros, &v), Refusal::none);  // exactly the limit
  EXPECT_EQ(parse_number_payload("1" + zeros + "0", &v), Refusal::oversized);
  EXPECT_EQ(check_text_payload(std::string(kMaxTextPayload, 'a')), Refusal::none);
  EXPECT_EQ(check_text_payload(std::string(kMaxTextPayload + 1, 'a')), Refusal::oversized);
}

TEST(Payload, TextIsAnyValidUtf8) {
  EXPECT_EQ(check_text_payload("COM1 118.500"), Refusal::none);
  EXPECT_EQ(check_text_payload("\xc3\xa9t\xc3\xa9 \xe2\x86\x91 \xf0\x9f\x9b\xa9"), Refusal::none);  // été ↑ 🛩
  EXPECT_EQ(check_text_payload("\xff"), Refusal::malformed);
  EXPECT_EQ(check_text_payload("\xc0\xaf"), Refusal::malformed);          // overlong '/'
  EXPECT_EQ(check_text_payload("\xed\xa0\x80"), Refusal::malformed);      // a surrogate
  EXPECT_EQ(check_text_payload("\xf4\x90\x80\x80"), Refusal::malformed);  // above U+10FFFF
  EXPECT_EQ(check_text_payload("\xe2\x86"), Refusal::malformed);          // cut short
}

TEST(Payload, StatusIsOnlineOrOffline) {
  EXPECT_EQ(parse_status_payload("online"), true);
  EXPECT_EQ(parse_status_payload("offline"), false);
  EXPECT_FALSE(parse_status_payload("Online"));
  EXPECT_FALSE(parse_status_payload(""));
  EXPECT_FALSE(parse_status_payload("online\n"));
}

TEST(GivesPayload, IsAJsonArrayOfNamesThatReadsBack) {
  const std::vector<std::string> names{"cockpit/lamp_test", "cockpit/dimmer[2]"};
  const std::string p = gives_payload(names);
  EXPECT_EQ(p, R"(["cockpit/lamp_test","cockpit/dimmer[2]"])");
  EXPECT_EQ(parse_gives_payload(p), names);
  EXPECT_EQ(gives_payload({}), "[]");
  EXPECT_EQ(parse_gives_payload(""), std::vector<std::string>{});
}

TEST(GivesPayload, AnythingElseIsRefusedWithAReason) {
  for (const char* bad :
       {"{}", "[1]", "[\"a\", 2]", "[\"cockpit/+\"]", "[\"\"]", "not json", "[\"a\"", "\"a\"", "[[\"a\"]]", "null"}) {
    std::string why;
    EXPECT_FALSE(parse_gives_payload(bad, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

}  // namespace
}  // namespace pb::mqtt
