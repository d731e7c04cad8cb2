#include "io/output_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/io_stage.hpp"

namespace pb {
namespace {

using test::table;

OutputChain make(OutputParams p) { return test::validated<OutputChain>(std::move(p)); }

// OutputParams named as a test gives them (the calibration as its table's points); what is not
// named is OutputParams' default.
struct Params {
  double slew = 0.0;
  double deadband = 0.0;
  std::vector<Point> calibrate = {};
  std::optional<std::array<double, 2>> limits = std::nullopt;
  std::optional<double> park = std::nullopt;
};

OutputChain chain(Params c) {
  OutputParams p;
  p.slew = c.slew;
  p.deadband = c.deadband;
  if (!c.calibrate.empty()) p.calibrate = table(std::move(c.calibrate));
  p.limits = c.limits;
  p.park = c.park;
  return make(std::move(p));
}

// A chain that has written its first target, at t = 0.
OutputChain started(Params c, double first) {
  auto out = chain(std::move(c));
  out.set_target(first, 0);
  out.advance(0);
  return out;
}

TEST(OutputChain, WithoutSlewTheTargetIsWrittenAtOnce) {
  auto out = make({});
  out.set_target(42, 0);
  EXPECT_EQ(out.advance(0), 42);
  EXPECT_FALSE(out.advance(0.1));  // unchanged: nothing to write
  out.set_target(-3, 0.2);
  EXPECT_EQ(out.advance(0.2), -3);
  EXPECT_FALSE(out.settling());
}

TEST(OutputChain, NothingIsWrittenBeforeAnyPositionIsKnown) {
  auto out = make({});
  EXPECT_FALSE(out.advance(0));
  EXPECT_FALSE(out.position_known());
}

TEST(OutputChain, FirstTargetWithUnknownPositionIsWrittenAsIs) {
  auto out = chain({.slew = 1});
  out.set_target(100, 0);
  EXPECT_EQ(out.advance(0), 100);
}

TEST(OutputChain, SlewLimitsTheRateInFromUnits) {
  auto out = chain({.slew = 10});
  out.set_position(0);
  out.set_target(10, 0);
  EXPECT_EQ(out.advance(0), 0);  // resync: where it is
  EXPECT_TRUE(out.settling());
  EXPECT_DOUBLE_EQ(*out.advance(0.5), 5);
  EXPECT_DOUBLE_EQ(*out.advance(2.0), 10);  // does not overshoot
  EXPECT_FALSE(out.settling());
  EXPECT_FALSE(out.advance(3.0));
}

TEST(OutputChain, SlewIsAppliedBeforeCalibration) {
  // degrees per second; degrees -> microseconds
  auto out = chain({.slew = 90, .calibrate = {{0, 1000}, {90, 1200}, {180, 2000}}});
  out.set_position(0);
  out.set_target(180, 0);
  out.advance(0);
  EXPECT_DOUBLE_EQ(*out.advance(0.5), 1100);  // 45 degrees
  EXPECT_DOUBLE_EQ(*out.advance(1.5), 1600);  // 135 degrees
  EXPECT_DOUBLE_EQ(out.position(), 135);
}

TEST(OutputChain, SlewIsNeverExceededOverRandomTargets) {
  OutputParams p;
  p.slew = 25;
  auto out = make(p);
  out.set_position(0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> target(-500, 500), gap(0, 0.2);
  double t = 0, last_pos = out.position(), last_t = 0;
  for (int i = 0; i < 5000; ++i) {
    t += gap(rng);
    if (i % 3 == 0) out.set_target(target(rng), t);
    else out.advance(t);
    double moved = std::fabs(out.position() - last_pos);
    ASSERT_LE(moved, p.slew * (t - last_t) + 1e-9) << "step " << i;
    last_pos = out.position();
    last_t = t;
  }
}

// track() is set_target() then advance() for a chain that tracks directly (issue 28's one
// step): the same writes and the same state over random targets (non-finite ones, inside the
// deadband, clamped by the limits), times that repeat or go back, and parks between.
TEST(OutputChain, TrackIsSetTargetThenAdvanceWhereItTracksDirectly) {
  const Params p{.deadband = 0.5, .calibrate = {{0, 1000}, {90, 1500}, {270, 2000}}, .limits = {{1100, 1900}}, .park = 0};
  auto fast = chain(p), plain = chain(p);
  std::mt19937 rng(28);
  std::uniform_real_distribution<double> target(-50, 320), gap(-0.01, 0.05);
  std::uniform_int_distribution<int> what(0, 19);
  double t = 0;
  int tracked = 0;
  for (int i = 0; i < 20000; ++i) {
    t += gap(rng);
    const int w = what(rng);
    if (w == 0) {
      fast.park(t), plain.park(t);
    } else if (w == 1) {
      fast.unpark(t), plain.unpark(t);
    }
    double v = target(rng);
    if (w == 2) v = std::nan("");
    if (w == 3) v = fast.target() + 0.2;  // inside the deadband
    std::optional<double> a;
    if (fast.tracks_directly()) {
      a = fast.track(v, t);
      ++tracked;
    } else {
      fast.set_target(v, t);
      a = fast.advance(t);
    }
    plain.set_target(v, t);
    const auto b = plain.advance(t);
    ASSERT_EQ(a, b) << "step " << i;
    ASSERT_EQ(fast.position(), plain.position()) << "step " << i;
    ASSERT_EQ(fast.target(), plain.target()) << "step " << i;
    ASSERT_EQ(fast.device_value(), plain.device_value()) << "step " << i;
    ASSERT_EQ(fast.settling(), plain.settling()) << "step " << i;
    ASSERT_EQ(fast.clamp_count(), plain.clamp_count()) << "step " << i;
    ASSERT_EQ(fast.rejected_targets(), plain.rejected_targets()) << "step " << i;
  }
  EXPECT_GT(tracked, 5000) << "the steps while tracking (about half) took the one-step path";
  EXPECT_GT(fast.clamp_count(), 0u);
  EXPECT_GT(fast.rejected_targets(), 0u);
}

TEST(OutputChain, OnlyATrackingChainWithAPositionAndNoSlewTracksDirectly) {
  EXPECT_FALSE(chain({}).tracks_directly()) << "no position known yet";
  EXPECT_TRUE(started({}, 10).tracks_directly());
  EXPECT_FALSE(started({.slew = 30}, 10).tracks_directly()) << "a slew moves it over time";
  auto parked = started({.park = 0}, 10);
  parked.park(0.1);
  EXPECT_FALSE(parked.tracks_directly()) << "parked";
  auto held = started({}, 10);
  held.hold(0.1);
  EXPECT_FALSE(held.tracks_directly()) << "held";
  held.unpark(0.2);
  EXPECT_TRUE(held.tracks_directly()) << "tracking again";
}

TEST(OutputChain, LimitsAreNeverCrossed) {
  auto out = chain({.slew = 300, .calibrate = {{-100, 500}, {0, 1500}, {100, 2500}}, .limits = {{900, 2100}}});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> target(-1000, 1000), gap(0, 0.05);
  double t = 0;
  for (int i = 0; i < 5000; ++i) {
    t += gap(rng);
    out.set_target(target(rng), t);
    if (auto v = out.advance(t)) {
      ASSERT_GE(*v, 900);
      ASSERT_LE(*v, 2100);
    }
    ASSERT_GE(out.device_value(), 900);
    ASSERT_LE(out.device_value(), 2100);
  }
  EXPECT_GT(out.clamp_count(), 0u);
}

TEST(OutputChain, ClampsAreCounted) {
  auto out = started({.limits = {{0, 10}}}, 5);
  EXPECT_EQ(out.clamp_count(), 0u);
  out.set_target(50, 0.1);
  EXPECT_EQ(out.advance(0.1), 10);
  EXPECT_EQ(out.clamp_count(), 1u);
  EXPECT_DOUBLE_EQ(out.position(), 50);  // the position is the block value; only the device is clamped
}

TEST(OutputChain, DeadbandIgnoresSmallTargetChanges) {
  auto out = started({.deadband = 0.5}, 10);
  out.set_target(10.4, 0.1);
  EXPECT_FALSE(out.advance(0.1));
  out.set_target(9.6, 0.2);
  EXPECT_FALSE(out.advance(0.2));
  out.set_target(10.6, 0.3);  // measured from the last accepted target, 10
  EXPECT_EQ(out.advance(0.3), 10.6);
}

TEST(OutputChain, ParkSlewsToTheParkValueAndUnparkSlewsBack) {
  auto out = chain({.slew = 100, .park = 0});
  EXPECT_DOUBLE_EQ(out.position(), 0);  // starts parked where stop left it
  out.set_target(100, 0);
  out.advance(0);
  out.advance(1);
  EXPECT_DOUBLE_EQ(out.position(), 100);
  out.park(1);
  EXPECT_TRUE(out.parked());
  EXPECT_DOUBLE_EQ(*out.advance(1.5), 50);  // slews, never jumps
  out.set_target(80, 1.6);                  // recorded, not followed while parked
  out.advance(2.0);
  EXPECT_DOUBLE_EQ(out.position(), 0);
  out.unpark(2.0);
  EXPECT_DOUBLE_EQ(*out.advance(2.5), 50);
  EXPECT_DOUBLE_EQ(*out.advance(3.0), 80);
  EXPECT_FALSE(out.settling());
}

// Parked some time after the last advance: the slew toward the old target stops at the value
// last written, it takes no step toward it after the outage (issue 13's checker saw one).
TEST(OutputChain, ParkTurnsAtTheLastValueWrittenNotWhereTheOldSlewWouldBeNow) {
  auto out = started({.slew = 100, .park = 0}, 100);
  EXPECT_DOUBLE_EQ(*out.advance(0.5), 50);
  out.park(0.6);  // no advance since 0.5: the device shows 50
  EXPECT_FALSE(out.advance(0.6));  // still 50: not 60
  EXPECT_DOUBLE_EQ(*out.advance(0.7), 40);
  // The same for hold (on_stale: hold, a reload's grace): it stays at what the device shows.
  auto held = started({.slew = 100, .park = 0}, 100);
  held.advance(0.5);
  held.hold(0.6);
  EXPECT_FALSE(held.advance(0.9));
  EXPECT_DOUBLE_EQ(held.position(), 50);
}

TEST(OutputChain, ParkWithoutParkValueHolds) {
  auto out = make({});
  out.set_target(7, 0);
  out.advance(0);
  out.park(1);
  out.set_target(9, 1);
  EXPECT_FALSE(out.advance(1));
  EXPECT_EQ(out.position(), 7);
  out.unpark(2);
  EXPECT_EQ(out.advance(2), 9);
}

TEST(OutputChain, ParkValueGoesThroughCalibrationAndLimits) {
  auto out = started({.calibrate = {{0, 1000}, {100, 2000}}, .limits = {{1100, 1900}}, .park = 0}, 50);
  out.park(1);
  EXPECT_EQ(out.advance(1), 1100);  // park 0 -> 1000 us -> limited to 1100
}

TEST(OutputChain, SetPositionThenSlewFromThere) {
  auto out = started({.slew = 10}, 0);
  out.set_position(50);  // after a reconnect the device reports 50
  EXPECT_EQ(out.advance(0), 50);
  EXPECT_DOUBLE_EQ(*out.advance(1), 40);
  EXPECT_DOUBLE_EQ(*out.advance(2), 30);
}

TEST(OutputChain, SetDevicePositionUsesTheInverseCalibration) {
  auto out = chain({.slew = 10, .calibrate = {{0, 1000}, {100, 2000}}});
  ASSERT_TRUE(out.set_device_position(1500));
  EXPECT_DOUBLE_EQ(out.position(), 50);
  out.set_target(60, 0);
  out.advance(0);
  EXPECT_DOUBLE_EQ(*out.advance(0.5), 1550);
}

TEST(OutputChain, SetDevicePositionFailsWithoutAnInverse) {
  auto out = chain({.calibrate = {{0, 1000}, {50, 1500}, {100, 1000}}});
  EXPECT_FALSE(out.set_device_position(1200));
  EXPECT_FALSE(out.position_known());
}

TEST(OutputChain, ADeviceValueBeyondTheTableIsSlewedBackInDeviceUnitsFirst) {
  // The console's test mode left a servo at 2100 us, past the table's 2000 us end: the chain
  // does not jump to 2000, it comes back at its device rate (100 units/s x 10 us/unit =
  // 1000 us/s), then slews on in from units toward its target.
  auto out = started({.slew = 100, .calibrate = {{0, 1000}, {100, 2000}}, .limits = {{900, 2100}}}, 50);
  ASSERT_TRUE(out.set_device_position(2100));
  EXPECT_DOUBLE_EQ(out.position(), 100);  // the nearest end of the table
  EXPECT_DOUBLE_EQ(out.device_excess(), 100);
  EXPECT_TRUE(out.settling());
  EXPECT_DOUBLE_EQ(*out.advance(0), 2100);  // no jump
  EXPECT_DOUBLE_EQ(*out.advance(0.05), 2050);
  EXPECT_DOUBLE_EQ(out.position(), 100);  // the position waits for the excess
  // 0.1 s in: the excess is gone; the remaining 0.05 s moved the position 5 units.
  EXPECT_DOUBLE_EQ(*out.advance(0.15), 1950);
  EXPECT_DOUBLE_EQ(out.position(), 95);
  EXPECT_DOUBLE_EQ(out.device_excess(), 0);
  double last = 1950, t = 0.15;
  while (out.settling()) {
    t += 0.004;
    auto v = out.advance(t);
    ASSERT_TRUE(v);
    EXPECT_LE(std::fabs(*v - last), 1000 * 0.004 + 1e-9);
    last = *v;
  }
  EXPECT_DOUBLE_EQ(last, 1500);
}

TEST(OutputChain, ABeyondTheTableValueIsHeldWithinTheLimitsAndWithoutASlewJumps) {
  OutputParams p;
  p.calibrate = table({{0, 1000}, {100, 2000}});
  p.limits = {{900, 2100}};
  auto fast = make(p);  // no slew: the device goes where the position says at once
  ASSERT_TRUE(fast.set_device_position(2500));
  EXPECT_DOUBLE_EQ(fast.device_excess(), 0);
  EXPECT_DOUBLE_EQ(*fast.advance(0), 2000);
  p.slew = 100;
  auto slewed = make(p);
  ASSERT_TRUE(slewed.set_device_position(2500));  // past the limits: from the limit
  EXPECT_DOUBLE_EQ(*slewed.advance(0), 2100);
  slewed.arrive(0);  // a stop out of time: at the goal at once, nothing left to take back
  EXPECT_DOUBLE_EQ(slewed.device_excess(), 0);
}

TEST(OutputChain, ResumeFromDeviceSlewsBackWhereTheTableHasNoInverse) {
  auto out = started({.slew = 10, .calibrate = {{0, 1000}, {50, 1500}, {100, 1000}}}, 50);  // at 1500
  out.resume_from_device(1300);  // the device was driven to 1300 from outside
  EXPECT_DOUBLE_EQ(out.position(), 50);
  EXPECT_DOUBLE_EQ(*out.advance(0), 1300);
  EXPECT_DOUBLE_EQ(*out.advance(0.5), 1350);  // 10 units/s x 10 us/unit
  EXPECT_DOUBLE_EQ(*out.advance(2), 1500);
  EXPECT_FALSE(out.settling());
  auto flat = started({.slew = 10, .calibrate = {{0, 1000}, {100, 1000}}}, 10);  // flat: no device rate
  flat.resume_from_device(1200);
  EXPECT_DOUBLE_EQ(flat.device_excess(), 0);
}

TEST(OutputChain, TimeGoingBackwardsMovesNothing) {
  auto out = chain({.slew = 10});
  out.set_position(0);
  out.set_target(100, 1.0);
  out.advance(1.0);
  EXPECT_FALSE(out.advance(0.5));
  EXPECT_EQ(out.position(), 0);
}

TEST(OutputChain, ParkAndUnparkBypassTheDeadband) {
  auto out = chain({.deadband = 5, .park = 10});
  out.set_target(12, 0);  // within the deadband of nothing: the first target is accepted
  EXPECT_EQ(out.advance(0), 12);
  out.park(1);
  EXPECT_EQ(out.advance(1), 10);  // 2 from 12, less than the deadband: parks anyway
  out.unpark(2);
  EXPECT_EQ(out.advance(2), 12);
}

TEST(OutputChain, TimerDrivenSettlingReachesTheTargetExactly) {
  auto out = chain({.slew = 7});
  out.set_position(0);
  out.set_target(10, 0);
  double t = 0;
  int writes = 0;
  while (out.settling() && t < 10) {
    t += 0.02;
    if (out.advance(t)) ++writes;
  }
  EXPECT_EQ(out.position(), 10);
  EXPECT_EQ(out.device_value(), 10);
  EXPECT_GT(writes, 10);  // it moved in steps, not in one jump
  EXPECT_NEAR(t, 10.0 / 7, 0.021);
}

TEST(OutputChain, NonFiniteTargetsAreRejected) {
  auto out = make({});
  out.set_target(3, 0);
  out.advance(0);
  out.set_target(std::nan(""), 0.1);
  out.set_target(INFINITY, 0.1);
  EXPECT_FALSE(out.advance(0.1));
  EXPECT_EQ(out.rejected_targets(), 2u);
}

TEST(OutputChain, AChainParkedBeforeItHadAPositionWritesNothingUntilUnparked) {
  // No park value, no position: a value computed from nothing measured is recorded, not shown.
  auto out = make({});
  out.park(0);
  out.set_target(33, 0);
  EXPECT_FALSE(out.advance(0.5));
  EXPECT_FALSE(out.position_known());
  out.unpark(1);  // nothing to slew from: the target is where it goes
  EXPECT_EQ(out.advance(1), 33);
}

TEST(OutputChain, HoldStaysWhereItIsWhateverTheParkValue) {
  auto out = started({.slew = 100, .park = 0}, 50);
  out.advance(1);
  ASSERT_DOUBLE_EQ(out.position(), 50);
  out.hold(1);
  EXPECT_TRUE(out.parked());
  EXPECT_TRUE(out.held());
  out.set_target(80, 1.2);
  EXPECT_FALSE(out.advance(2));
  EXPECT_DOUBLE_EQ(out.position(), 50);
  out.park(2);  // from held to parked: now it goes to the park value
  EXPECT_FALSE(out.held());
  EXPECT_DOUBLE_EQ(*out.advance(2.25), 25);
}

TEST(OutputChain, TheFirstTargetAfterAParkIgnoresTheDeadband) {
  // The target from before an outage must not survive it: 10.5 is within the deadband of the
  // old 10 but is what was measured afterwards, so that is where the needle goes.
  auto out = chain({.deadband = 1, .park = 0});
  out.set_target(10, 0);
  EXPECT_EQ(out.advance(0), 10);
  out.park(1);
  EXPECT_EQ(out.advance(1), 0);
  out.set_target(10.5, 2);
  out.unpark(2);
  EXPECT_EQ(out.advance(2), 10.5);
  out.set_target(10.8, 3);  // tracking again: the deadband applies
  EXPECT_FALSE(out.advance(3));
}

TEST(OutputChain, ArriveEndsASlewAtOnce) {
  auto out = started({.slew = 10, .park = 0}, 100);
  out.advance(20);
  out.park(20);
  EXPECT_DOUBLE_EQ(*out.advance(21), 90);
  out.arrive(21.5);
  EXPECT_EQ(out.advance(21.5), 0);
  EXPECT_FALSE(out.settling());
}

TEST(OutputChain, ParkingTurnsBackFromTheLastWrittenPosition) {
  // Between two ticks the slew would have moved on toward a target that is no longer true;
  // parked at that moment, the needle turns back from where it was last written, not after
  // one more step away from park.
  auto out = started({.slew = 100, .park = 0}, 100);
  EXPECT_DOUBLE_EQ(*out.advance(0.2), 20);
  out.park(0.3);  // the value went stale at 0.3; the last write was 20 at 0.2
  EXPECT_DOUBLE_EQ(*out.advance(0.35), 15);
}

TEST(OutputChain, ValidateRejectsBadParameters) {
  OutputParams p;
  p.slew = -1;
  EXPECT_TRUE(OutputChain::validate(p));
  p = {};
  p.limits = {{10, 0}};
  auto err = OutputChain::validate(p);
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("lo <= hi"), std::string::npos) << *err;
  p = {};
  p.deadband = -0.1;
  EXPECT_TRUE(OutputChain::validate(p));
}

}  // namespace
}  // namespace pb
