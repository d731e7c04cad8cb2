// core/io/threshold: a lamp from a level, with hysteresis.
#include "io/threshold.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace pb {
namespace {

// What the lamp shows after each value, fed in order (a threshold remembers its state).
std::vector<double> lamp(Threshold t, std::initializer_list<double> values) {
  std::vector<double> out;
  for (double v : values) out.push_back(t.apply(v));
  return out;
}

TEST(Threshold, LitAtOrAboveTheLevel) {
  EXPECT_EQ(lamp(Threshold(10.5, false, 0.0), {10.4, 10.5, 12.0, 10.49}), (std::vector<double>{0, 1, 1, 0}));
}

TEST(Threshold, BelowLightsAtOrUnderTheLevel) {
  // A low-volts annunciator.
  EXPECT_EQ(lamp(Threshold(10.5, true, 0.0), {12.0, 10.5, 9.0, 10.51}), (std::vector<double>{0, 1, 1, 0}));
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
  EXPECT_EQ(lamp(Threshold(10.0, true, 0.5), {10.0, 10.5, 10.51, 10.2}), (std::vector<double>{1, 1, 0, 0}));
}

TEST(Threshold, NonFiniteKeepsTheLastState) {
  EXPECT_EQ(lamp(Threshold(1.0, false, 0.0),
                 {2.0, std::numeric_limits<double>::quiet_NaN(), 0.0, std::numeric_limits<double>::infinity()}),
            (std::vector<double>{1, 1, 0, 0}));
}

}  // namespace
}  // namespace pb
