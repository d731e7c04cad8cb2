// core/io/threshold: a lamp from a level, with hysteresis.
#include "io/threshold.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pb {
namespace {

TEST(Threshold, LitAtOrAboveTheLevel) {
  Threshold t(10.5, false, 0.0);
  EXPECT_EQ(t.apply(10.4), 0.0);
  EXPECT_EQ(t.apply(10.5), 1.0);
  EXPECT_EQ(t.apply(12.0), 1.0);
  EXPECT_EQ(t.apply(10.49), 0.0);
}

TEST(Threshold, BelowLightsAtOrUnderTheLevel) {
  Threshold t(10.5, true, 0.0);  // a low-volts annunciator
  EXPECT_EQ(t.apply(12.0), 0.0);
  EXPECT_EQ(t.apply(10.5), 1.0);
  EXPECT_EQ(t.apply(9.0), 1.0);
  EXPECT_EQ(t.apply(10.51), 0.0);
}

TEST(Threshold, HysteresisKeepsALitLampLitUntilFarEnoughBack) {
  Threshold t(10.0, false, 0.5);
  EXPECT_EQ(t.apply(9.9), 0.0);   // dark: needs the level itself
  EXPECT_EQ(t.apply(10.0), 1.0);
  EXPECT_EQ(t.apply(9.6), 1.0);   // within the hysteresis: still lit
  EXPECT_EQ(t.apply(9.5), 1.0);   // exactly at level - hysteresis: still lit
  EXPECT_EQ(t.apply(9.49), 0.0);
  EXPECT_EQ(t.apply(9.8), 0.0);   // dark again: 9.8 is not enough
}

TEST(Threshold, HysteresisBelow) {
  Threshold t(10.0, true, 0.5);
  EXPECT_EQ(t.apply(10.0), 1.0);
  EXPECT_EQ(t.apply(10.5), 1.0);
  EXPECT_EQ(t.apply(10.51), 0.0);
  EXPECT_EQ(t.apply(10.2), 0.0);
}

TEST(Threshold, NonFiniteKeepsTheLastState) {
  Threshold t(1.0, false, 0.0);
  EXPECT_EQ(t.apply(2.0), 1.0);
  EXPECT_EQ(t.apply(std::numeric_limits<double>::quiet_NaN()), 1.0);
  EXPECT_EQ(t.apply(0.0), 0.0);
  EXPECT_EQ(t.apply(std::numeric_limits<double>::infinity()), 0.0);
}

}  // namespace
}  // namespace pb
