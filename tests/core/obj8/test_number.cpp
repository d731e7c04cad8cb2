// R0b: number tokens in full floating-point syntax, and nothing else.
#include <gtest/gtest.h>

#include "obj8/number.hpp"

namespace pb::obj8 {
namespace {

TEST(Obj8Number, R0b_AcceptsFullFloatingPointSyntax) {
  EXPECT_EQ(parse_number("1"), 1.0);
  EXPECT_EQ(parse_number("-2.5"), -2.5);
  EXPECT_EQ(parse_number(".25"), 0.25);
  EXPECT_EQ(parse_number("5."), 5.0);
  EXPECT_EQ(parse_number("1e-3"), 1e-3);
  EXPECT_EQ(parse_number("-1.5E+2"), -150.0);
  EXPECT_EQ(parse_number("+7"), 7.0);
  EXPECT_EQ(parse_number("-0.00000001"), -1e-8);
}

TEST(Obj8Number, R0b_RejectsWhatIsNotOneNumber) {
  for (const char* bad : {"1.2.3", "", "+", "-", "+-1", "1,5", "abc", "1x", "0x10", "nan", "inf", "-infinity",
                          "1e", "1e+", "e5", ".", "1 2", "1e400", "--1"})
    EXPECT_FALSE(parse_number(bad).has_value()) << bad;
}

TEST(Obj8Number, IntegersForTris) {
  EXPECT_EQ(parse_integer("240"), 240);
  EXPECT_EQ(parse_integer("+3"), 3);
  EXPECT_FALSE(parse_integer("2.5").has_value());
  EXPECT_FALSE(parse_integer("x").has_value());
  EXPECT_FALSE(parse_integer("99999999999999999999999").has_value());
}

}  // namespace
}  // namespace pb::obj8
