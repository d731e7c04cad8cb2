// Line texts and durations of the gpio settings.
#include "drivers/gpio/line_spec.hpp"

#include <gtest/gtest.h>

namespace pb::gpio {
namespace {

using namespace std::chrono_literals;

TEST(GpioLineSpec, NumbersAreOffsetsAndOtherTextsNames) {
  std::string why;
  EXPECT_EQ(parse_line_ref("17", why), (LineRef{17u, {}}));
  EXPECT_EQ(parse_line_ref("0", why), (LineRef{0u, {}}));
  EXPECT_EQ(parse_line_ref("GPIO22", why), (LineRef{std::nullopt, "GPIO22"}));
  EXPECT_EQ(parse_line_ref("GPIO22", why)->text(), "GPIO22");
  EXPECT_EQ(parse_line_ref("17", why)->text(), "17");
}

TEST(GpioLineSpec, BadLinesSayWhatIsValid) {
  std::string why;
  EXPECT_FALSE(parse_line_ref("-1", why));
  EXPECT_EQ(why, "expected a line offset 0..65535 or a line name, got '-1'");
  EXPECT_FALSE(parse_line_ref("70000", why));
  EXPECT_FALSE(parse_line_ref("", why));
  EXPECT_NE(why.find("empty"), std::string::npos);
  EXPECT_FALSE(parse_line_ref("GPIO 22", why));
  EXPECT_NE(why.find("no spaces"), std::string::npos);
}

TEST(GpioLineSpec, DurationsNeedAUnitUnlessZero) {
  std::string why;
  EXPECT_EQ(parse_duration("5ms", why), 5000us);
  EXPECT_EQ(parse_duration("250us", why), 250us);
  EXPECT_EQ(parse_duration("0.02s", why), 20000us);
  EXPECT_EQ(parse_duration("20 ms", why), 20000us);
  EXPECT_EQ(parse_duration("0", why), 0us);
  EXPECT_FALSE(parse_duration("5", why));
  EXPECT_EQ(why, "a duration needs a unit (us, ms or s), e.g. 5ms; got '5'");
  EXPECT_FALSE(parse_duration("5min", why));
  EXPECT_EQ(why, "unknown unit 'min' in '5min'; units: us, ms, s");
  EXPECT_FALSE(parse_duration("11s", why));
  EXPECT_FALSE(parse_duration("-1ms", why));
  EXPECT_FALSE(parse_duration("soon", why));
}

TEST(GpioLineSpec, MatrixKeyChannelIsNameRowColumn) { EXPECT_EQ(matrix_key_channel("keys", 2, 0), "keys.2.0"); }

}  // namespace
}  // namespace pb::gpio
