// core/io/segment_text: the 7-segment rules (decimal points, blanking, overflow) and numbers
// fitted to a number of digits.
#include "io/segment_text.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pb {
namespace {

TEST(SegmentImage, PointsLightTheDigitBeforeThemAndTakeNoDigit) {
  auto img = segment_image("118.250", 6);
  EXPECT_EQ(img.glyphs, "118250");
  EXPECT_EQ(img.points, 1u << 2);  // after the third digit
  EXPECT_FALSE(img.overflow);
  EXPECT_EQ(segment_image("1.2.3.4.", 4).points, 0x0F);
  EXPECT_EQ(segment_image("12,5", 3).points, 1u << 1);  // a comma is a point too
}

TEST(SegmentImage, RightAlignedWithBlanksToTheLeft) {
  auto img = segment_image("118.25", 8);
  EXPECT_EQ(img.glyphs, "   11825");
  EXPECT_EQ(img.points, 1u << 5);
  EXPECT_EQ(segment_image("", 4).glyphs, "    ");
  EXPECT_EQ(segment_image("-5", 4).glyphs, "  -5");
}

TEST(SegmentImage, APointWithNoDigitBeforeItGetsABlankDigit) {
  auto lead = segment_image(".5", 3);
  EXPECT_EQ(lead.glyphs, "  5");
  EXPECT_EQ(lead.points, 1u << 1);
  auto twice = segment_image("1..2", 4);
  EXPECT_EQ(twice.glyphs, " 1 2");
  EXPECT_EQ(twice.points, (1u << 1) | (1u << 2));
}

TEST(SegmentImage, CharactersADigitCannotShowAreBlank) {
  EXPECT_EQ(segment_image("a;b/c", 5).glyphs, "a b c");  // ; and / are the board's syntax too
  EXPECT_EQ(segment_image("HI\x01!", 4).glyphs, "HI  ");
  EXPECT_EQ(segment_image("-_ x", 4).glyphs, "-_ x");
}

TEST(SegmentImage, OverflowIsDashesNeverACutNumber) {
  auto img = segment_image("1118.25", 5);
  EXPECT_EQ(img.glyphs, "-----");
  EXPECT_EQ(img.points, 0u);
  EXPECT_TRUE(img.overflow);
  EXPECT_FALSE(segment_image("11182.5", 6).overflow);  // six digits and a point fit six
}

TEST(SegmentImage, DigitsAreClampedToWhatAModuleHas) {
  EXPECT_EQ(segment_image("1", 0).glyphs.size(), 1u);
  EXPECT_EQ(segment_image("1", 12).glyphs.size(), 8u);
}

TEST(FitNumber, AsManyDecimalsAsFit) {
  EXPECT_EQ(fit_number(118.25, 6), "118.25");
  EXPECT_EQ(fit_number(118.25, 8), "118.25");
  EXPECT_EQ(fit_number(1234.5678, 4), "1235");
  EXPECT_EQ(fit_number(1234.5678, 6), "1234.57");
  EXPECT_EQ(fit_number(-0.5, 4), "-0.5");
  EXPECT_EQ(fit_number(-0.0001, 2), "0");
  EXPECT_EQ(fit_number(3, 1), "3");
  EXPECT_EQ(fit_number(12345, 4), "");
  EXPECT_EQ(fit_number(std::nan(""), 4), "");
  EXPECT_TRUE(segment_image(fit_number(12345, 4), 4).glyphs == "    ");  // "" is blank, not a number
}

}  // namespace
}  // namespace pb
