#include "io/axis_input.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/io_stage.hpp"

namespace pb {
namespace {

using test::table;

// A pot read 0..1000 calibrated to 0..1.
AxisParams throttle() {
  AxisParams p;
  p.calibrate = table({{0, 0}, {1000, 1}});
  return p;
}

// A yoke read 0..1000 calibrated to -1..1, centre 0.
AxisParams yoke() {
  AxisParams p;
  p.calibrate = table({{0, -1}, {1000, 1}});
  p.centre = 0.0;
  return p;
}

AxisInput make(const AxisParams& p) { return test::validated<AxisInput>(p); }

// What validate() says of `p`: "" where it accepts it.
std::string refusal(const AxisParams& p) { return AxisInput::validate(p).value_or(""); }

// The throttle smoothed with the time constant `smooth` (s), reporting changes of `min_change`.
AxisParams smoothed(double smooth, double min_change = 0.0) {
  auto p = throttle();
  p.smooth = smooth;
  p.min_change = min_change;
  return p;
}

TEST(AxisInput, FirstSampleIsReportedAndRawKept) {
  auto a = make(throttle());
  auto v = a.on_sample(250, 0.0);
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(*v, 0.25);
  EXPECT_EQ(a.raw(), 250);
  EXPECT_DOUBLE_EQ(a.output(), 0.25);
  EXPECT_FALSE(a.settling());
}

TEST(AxisInput, RestartReportsTheNextSampleAsItIsWithNoHistory) {
  // After an outage nothing from before it is blended in, and an unchanged value is reported
  // again (it was measured again).
  auto a = make(smoothed(0.1, 0.05));
  a.on_sample(0, 0.0);
  a.on_sample(1000, 0.01);  // smoothing toward 1
  ASSERT_TRUE(a.settling());
  a.restart();
  EXPECT_FALSE(a.settling());
  auto v = a.on_sample(500, 5.0);
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(*v, 0.5);  // not a blend of the old output and 0.5
  a.restart();
  v = a.on_sample(500, 6.0);  // the same value again, within min_change: still reported
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(*v, 0.5);
}

TEST(AxisInput, CalibrationClampsOutsideTheTable) {
  auto a = make(throttle());
  EXPECT_EQ(*a.on_sample(1200, 0), 1.0);
  EXPECT_EQ(*a.on_sample(-30, 0.01), 0.0);
}

TEST(AxisInput, WithoutCalibrationRawPassesThrough) {
  AxisParams p;
  auto a = make(p);
  EXPECT_EQ(*a.on_sample(512, 0), 512);
}

TEST(AxisInput, SameValueIsNotReportedAgain) {
  auto a = make(throttle());
  a.on_sample(500, 0);
  EXPECT_FALSE(a.on_sample(500, 0.01));
}

TEST(AxisInput, InvertIsWithinTheCalibratedRange) {
  auto p = throttle();
  p.calibrate = table({{0, 10}, {1000, 20}});
  p.invert = true;
  auto a = make(p);
  EXPECT_DOUBLE_EQ(a.shape(0), 20);
  EXPECT_DOUBLE_EQ(a.shape(1000), 10);
  EXPECT_DOUBLE_EQ(a.shape(250), 17.5);
}

TEST(AxisInput, CentreDeadzoneGivesExactlyCentre) {
  auto p = yoke();
  p.deadzone = 0.1;
  auto a = make(p);
  EXPECT_EQ(a.shape(500), 0.0);
  EXPECT_EQ(a.shape(540), 0.0);  // 0.08
  EXPECT_EQ(a.shape(460), 0.0);
  EXPECT_GT(a.shape(560), 0.0);  // 0.12
  EXPECT_LT(a.shape(440), 0.0);
  EXPECT_DOUBLE_EQ(a.shape(1000), 1.0);  // still reaches the ends
  EXPECT_DOUBLE_EQ(a.shape(0), -1.0);
}

TEST(AxisInput, DeadzoneRescalesLinearlyOutsideIt) {
  auto p = yoke();
  p.deadzone = 0.2;
  auto a = make(p);
  // v 0.6 is (0.6 - 0.2) / (1 - 0.2) = 0.5 of the way out.
  EXPECT_NEAR(a.shape(800), 0.5, 1e-12);
  EXPECT_NEAR(a.shape(200), -0.5, 1e-12);
}

TEST(AxisInput, EndDeadzonesReachTheEndsEarly) {
  auto p = throttle();
  p.deadzone_ends = {0.05, 0.1};
  auto a = make(p);
  EXPECT_EQ(a.shape(30), 0.0);
  EXPECT_EQ(a.shape(50), 0.0);
  EXPECT_EQ(a.shape(900), 1.0);
  EXPECT_EQ(a.shape(950), 1.0);
  EXPECT_NEAR(a.shape(475), 0.5, 1e-12);  // midpoint of [0.05, 0.9]
}

TEST(AxisInput, DeadzonesKeepTheOutputContinuous) {
  auto p = yoke();
  p.deadzone = 0.1;
  p.deadzone_ends = {0.05, 0.05};
  auto a = make(p);
  // Continuous and monotonic: small raw steps give small output steps everywhere.
  double prev = a.shape(0);
  for (double raw = 0.1; raw <= 1000; raw += 0.1) {
    double v = a.shape(raw);
    EXPECT_GE(v, prev);
    EXPECT_LT(v - prev, 0.001) << "step at raw " << raw;
    prev = v;
  }
}

TEST(AxisInput, ExponentCurveOnEachSideOfTheCentre) {
  auto p = yoke();
  p.curve.exponent = 2;
  auto a = make(p);
  EXPECT_NEAR(a.shape(750), 0.25, 1e-12);   // 0.5^2
  EXPECT_NEAR(a.shape(250), -0.25, 1e-12);  // sign kept
  EXPECT_DOUBLE_EQ(a.shape(1000), 1.0);
}

TEST(AxisInput, ExponentCurveUnipolarFromLo) {
  auto p = throttle();
  p.calibrate = table({{0, 10}, {1000, 20}});
  p.curve.exponent = 2;
  auto a = make(p);
  EXPECT_NEAR(a.shape(500), 12.5, 1e-12);  // 10 + 10 * 0.5^2
}

TEST(AxisInput, TableCurve) {
  auto p = throttle();
  p.curve.table = table({{0, 0}, {0.5, 0.2}, {1, 1}});
  auto a = make(p);
  EXPECT_NEAR(a.shape(250), 0.1, 1e-12);
  EXPECT_NEAR(a.shape(750), 0.6, 1e-12);
}

TEST(AxisInput, StagesRunInOrderCalibrateInvertDeadzoneCurve) {
  // raw 100 -> calibrate 0.1 -> invert 0.9 -> end deadzone 0.2 at hi: 1.0 -> curve table 1 -> 0.5
  // In any other order the result differs (e.g. curve before invert would give 1 - curve(0.1)).
  auto p = throttle();
  p.invert = true;
  p.deadzone_ends = {0.0, 0.2};
  p.curve.table = table({{0, 0}, {1, 0.5}});
  auto a = make(p);
  EXPECT_DOUBLE_EQ(a.shape(100), 0.5);
  // raw 600 -> 0.6 -> 0.4 -> 0.4 / 0.8 = 0.5 -> 0.25
  EXPECT_DOUBLE_EQ(a.shape(600), 0.25);
}

TEST(AxisInput, SmoothingFollowsTheExactExponential) {
  auto a = make(smoothed(0.1));
  a.on_sample(0, 0.0);
  auto v = a.on_sample(1000, 0.1);  // one tau later
  ASSERT_TRUE(v);
  EXPECT_NEAR(*v, 1 - std::exp(-1.0), 1e-12);
  EXPECT_TRUE(a.settling());
  v = a.advance(0.3);  // three tau after the step
  ASSERT_TRUE(v);
  EXPECT_NEAR(*v, 1 - std::exp(-3.0), 1e-12);
}

TEST(AxisInput, SmoothingDoesNotDependOnTheTickRate) {
  auto p = throttle();
  p.smooth = 0.05;
  auto coarse = make(p), fine = make(p);
  coarse.on_sample(0, 0);
  fine.on_sample(0, 0);
  coarse.on_sample(800, 0.01);
  fine.on_sample(800, 0.01);
  coarse.advance(0.11);
  for (int i = 1; i <= 100; ++i) fine.advance(0.01 + i * 0.001);
  EXPECT_NEAR(coarse.output(), fine.output(), 1e-12);
  EXPECT_NEAR(coarse.output(), 0.8 * (1 - std::exp(-0.11 / 0.05)), 1e-12);
}

TEST(AxisInput, SettlesToTheExactTargetAndStops) {
  auto p = throttle();
  p.smooth = 0.1;
  p.settle_epsilon = 1e-3;
  auto a = make(p);
  a.on_sample(0, 0);
  a.on_sample(500, 0);
  std::optional<double> last;
  double t = 0;
  while (a.settling() && t < 10) {
    t += 0.05;
    if (auto v = a.advance(t)) last = v;
  }
  EXPECT_FALSE(a.settling());
  ASSERT_TRUE(last);
  EXPECT_EQ(*last, 0.5);
  EXPECT_EQ(a.output(), 0.5);
  EXPECT_FALSE(a.advance(t + 1));
  // ln(0.5 / 1e-3) * tau = 0.62 s: it settles when it should, not before.
  EXPECT_GT(t, 0.6);
  EXPECT_LT(t, 0.7);
}

TEST(AxisInput, MinChangeSuppressesSmallChanges) {
  auto p = throttle();
  p.min_change = 0.01;
  auto a = make(p);
  a.on_sample(500, 0);
  EXPECT_FALSE(a.on_sample(505, 0.01));  // 0.005
  EXPECT_FALSE(a.on_sample(509, 0.02));  // 0.009 from the reported 0.5
  auto v = a.on_sample(511, 0.03);       // 0.011
  ASSERT_TRUE(v);
  EXPECT_DOUBLE_EQ(*v, 0.511);
  EXPECT_DOUBLE_EQ(a.reported(), 0.511);
}

TEST(AxisInput, MinChangeStillReportsTheEnds) {
  auto p = throttle();
  p.min_change = 0.05;
  auto a = make(p);
  a.on_sample(20, 0);
  auto v = a.on_sample(0, 0.01);
  ASSERT_TRUE(v);
  EXPECT_EQ(*v, 0.0);
}

TEST(AxisInput, MinChangeDoesNotStopTheSettledTarget) {
  auto a = make(smoothed(0.1, 0.1));
  a.on_sample(0, 0);
  a.on_sample(550, 0);
  double t = 0;
  while (a.settling() && t < 10) a.advance(t += 0.01);
  EXPECT_EQ(a.reported(), 0.55);
}

TEST(AxisInput, MinChangeStillReportsTheCentre) {
  auto p = yoke();
  p.min_change = 0.1;
  auto a = make(p);
  a.on_sample(520, 0);  // 0.04
  auto v = a.on_sample(500, 0.01);
  ASSERT_TRUE(v);
  EXPECT_EQ(*v, 0.0);
}

TEST(AxisInput, AdvanceDoesNothingWhenNotSettling) {
  auto a = make(smoothed(0.1));
  EXPECT_FALSE(a.advance(1));  // no sample yet
  a.on_sample(400, 0);
  EXPECT_FALSE(a.settling());  // the first sample is the value itself
  EXPECT_FALSE(a.advance(1));
}

TEST(AxisInput, SmoothingWithTimeGoingBackwardsDoesNotMove) {
  auto a = make(smoothed(0.1));
  a.on_sample(0, 1.0);
  a.on_sample(1000, 0.5);  // earlier than the last update: no time passed
  EXPECT_EQ(a.output(), 0.0);
  EXPECT_TRUE(a.settling());
  EXPECT_NEAR(*a.advance(1.1), 1 - std::exp(-1.0), 1e-12);
}

TEST(AxisInput, NonFiniteSamplesAreIgnored) {
  auto a = make(throttle());
  a.on_sample(300, 0);
  EXPECT_FALSE(a.on_sample(std::nan(""), 0.1));
  EXPECT_EQ(a.rejected_samples(), 1u);
  EXPECT_DOUBLE_EQ(a.output(), 0.3);
}

TEST(AxisInput, ValidateRejectsRangeStagesWithoutCalibration) {
  AxisParams p;
  p.invert = true;
  EXPECT_NE(refusal(p).find("invert needs calibrate"), std::string::npos) << refusal(p);
}

TEST(AxisInput, ValidateRejectsDeadzoneWithoutCentre) {
  auto p = throttle();
  p.deadzone = 0.1;
  EXPECT_NE(refusal(p).find("needs centre"), std::string::npos) << refusal(p);
}

TEST(AxisInput, ValidateRejectsDeadzonesCoveringASide) {
  auto p = yoke();
  p.deadzone = 0.6;
  p.deadzone_ends = {0.5, 0};
  EXPECT_TRUE(AxisInput::validate(p));
}

TEST(AxisInput, ValidateRejectsBadExponentAndSmooth) {
  auto p = throttle();
  p.curve.exponent = 0;
  EXPECT_TRUE(AxisInput::validate(p));
  p = throttle();
  p.smooth = -1;
  EXPECT_TRUE(AxisInput::validate(p));
}

}  // namespace
}  // namespace pb
