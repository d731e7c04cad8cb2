#include "io/encoder_input.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/io_stage.hpp"

namespace pb {
namespace {

using test::table;

EncoderInput make(EncoderParams p) { return test::validated<EncoderInput>(std::move(p)); }

// The default knob with a detent every `n` transitions.
EncoderParams detent(int n) {
  EncoderParams p;
  p.detent = n;
  return p;
}

// A knob whose value wraps around between min and max, in steps of `step`.
EncoderParams wrapping(double min, double max, double step = 1.0) {
  return {.step = step, .accel = std::nullopt, .min = min, .max = max, .wrap = true};
}

// Drives the two lines one Gray-code transition at a time, as an edge-event driver would.
struct Knob {
  EncoderInput& enc;
  int state = 0;  // (a << 1) | b
  int reports = 0;
  explicit Knob(EncoderInput& e) : enc(e) { enc.set_lines(false, false); }

  void transition(int dir, double t) {
    static constexpr int seq[4] = {0, 1, 3, 2};  // 00 01 11 10
    int pos = 0;
    while (seq[pos] != state) ++pos;
    int next = seq[(pos + (dir > 0 ? 1 : 3)) % 4];
    int changed = next ^ state;
    state = next;
    int which = changed == 2 ? 0 : 1;
    bool level = which == 0 ? (next & 2) : (next & 1);
    if (enc.on_line(which, level, t)) ++reports;
  }
  void turn(int dir, int transitions, double t) {
    for (int i = 0; i < transitions; ++i) transition(dir, t);
  }
};

class EncoderDetents : public ::testing::TestWithParam<int> {};

TEST_P(EncoderDetents, QuadratureCountsOneDetentPerNTransitionsBothWays) {
  const int n = GetParam();
  auto enc = make(detent(n));
  Knob knob(enc);
  for (int i = 0; i < n - 1; ++i) knob.transition(+1, 0);
  EXPECT_EQ(enc.value(), 0) << "a detent before " << n << " transitions";
  knob.transition(+1, 0);
  EXPECT_EQ(enc.value(), 1);
  knob.turn(+1, 2 * n, 1);
  EXPECT_EQ(enc.value(), 3);
  knob.turn(-1, 5 * n, 2);
  EXPECT_EQ(enc.value(), -2);
  EXPECT_EQ(enc.detents(), -2);
  EXPECT_EQ(enc.invalid_transitions(), 0u);
}

INSTANTIATE_TEST_SUITE_P(TransitionsPerDetent, EncoderDetents, ::testing::Values(1, 2, 4));

TEST(EncoderInput, BounceOnOneLineDoesNotCount) {
  for (int n : {2, 4}) {
    auto enc = make(detent(n));
    Knob knob(enc);
    for (int i = 0; i < 20; ++i) {  // a-b-a jitter: forward, back, forward, back...
      knob.transition(+1, 0.001 * i);
      knob.transition(-1, 0.001 * i);
    }
    EXPECT_EQ(enc.value(), 0) << n;
    EXPECT_EQ(knob.reports, 0) << n;
  }
}

TEST(EncoderInput, BounceAtTheDetentDoesNotDoubleCount) {
  auto enc = make(detent(4));
  Knob knob(enc);
  knob.turn(+1, 4, 0);
  EXPECT_EQ(enc.value(), 1);
  for (int i = 0; i < 5; ++i) {
    knob.transition(-1, 0.01);
    knob.transition(+1, 0.01);
  }
  EXPECT_EQ(enc.value(), 1);
}

TEST(EncoderInput, MissedTransitionDoesNotLoseTheDetent) {
  auto enc = make(detent(4));
  enc.set_lines(false, false);  // rest 00
  // One detent forward sampled with the 01 -> 11 step missed: 00, 01, 10 (both changed), 00.
  enc.on_lines(false, true, 0.0);
  enc.on_lines(true, false, 0.01);
  EXPECT_EQ(enc.invalid_transitions(), 1u);
  EXPECT_EQ(enc.on_lines(false, false, 0.02), 1);
  // ... and the next full detent counts at its click, not one transition early or late.
  enc.on_lines(false, true, 1.0);
  enc.on_lines(true, true, 1.01);
  EXPECT_EQ(enc.value(), 1);
  enc.on_lines(true, false, 1.02);
  EXPECT_EQ(enc.value(), 1);
  EXPECT_EQ(enc.on_lines(false, false, 1.03), 2);
}

TEST(EncoderInput, HalfTurnAndBackDoesNotCount) {
  auto enc = make(detent(4));
  Knob knob(enc);
  knob.turn(+1, 2, 0);
  knob.turn(-1, 2, 0.1);
  EXPECT_EQ(enc.value(), 0);
  EXPECT_EQ(knob.reports, 0);
}

TEST(EncoderInput, TwoTransitionDetentsRestInBothStatesOfTheSameParity) {
  auto enc = make(detent(2));
  enc.set_lines(true, true);  // rest 11; 00 is the other rest
  EXPECT_FALSE(enc.on_line(1, false, 0));    // 10
  EXPECT_EQ(enc.on_line(0, false, 0.1), 1);  // 00: a detent
  EXPECT_FALSE(enc.on_line(1, true, 0.2));   // 01
  EXPECT_EQ(enc.on_line(0, true, 0.3), 2);   // 11: a detent
}

TEST(EncoderInput, OneTransitionDetentBounceReturnsToTheSameValue) {
  auto enc = make(detent(1));
  Knob knob(enc);
  knob.transition(+1, 0);
  knob.transition(-1, 0);
  EXPECT_EQ(enc.value(), 0);
}

TEST(EncoderInput, ReverseSwapsDirection) {
  EncoderParams p;
  p.reverse = true;
  auto enc = make(p);
  Knob knob(enc);
  knob.turn(+1, 4, 0);
  EXPECT_EQ(enc.value(), -1);
}

TEST(EncoderInput, SampledDoubleTransitionIsIgnoredAndCounted) {
  auto enc = make(detent(1));
  enc.set_lines(false, false);
  EXPECT_FALSE(enc.on_lines(true, true, 0));  // 00 -> 11: both changed
  EXPECT_EQ(enc.invalid_transitions(), 1u);
  EXPECT_EQ(enc.value(), 0);
  EXPECT_EQ(enc.on_lines(true, false, 0.1), 1);  // 11 -> 10 is forward from the resynced state
}

TEST(EncoderInput, FirstReportOfEachLineOnlyRecords) {
  auto enc = make(detent(1));
  EXPECT_FALSE(enc.on_line(0, true, 0));
  EXPECT_FALSE(enc.on_line(1, true, 0));  // now 11 known
  EXPECT_EQ(enc.value(), 0);
  EXPECT_EQ(enc.on_line(1, false, 0.1), 1);  // 11 -> 10: forward
}

TEST(EncoderInput, ButtonsStepUpAndDown) {
  EncoderParams p;
  p.step = 0.5;
  auto enc = make(p);
  EXPECT_EQ(enc.on_up(0), 0.5);
  EXPECT_EQ(enc.on_up(1), 1.0);
  EXPECT_EQ(enc.on_down(2), 0.5);
}

TEST(EncoderInput, ClampAtLimits) {
  EncoderParams p;
  p.min = 0;
  p.max = 2;
  auto enc = make(p);
  enc.on_up(0);
  enc.on_up(1);
  EXPECT_FALSE(enc.on_up(2));  // at max: no change to report
  EXPECT_EQ(enc.value(), 2);
  enc.set_value(-10);
  EXPECT_EQ(enc.value(), 0);
  EXPECT_FALSE(enc.on_down(3));
}

TEST(EncoderInput, WrapLikeAHeading) {
  auto enc = make(wrapping(0, 360));
  enc.set_value(359);
  EXPECT_EQ(enc.on_up(0), 0);
  EXPECT_EQ(enc.on_down(10), 359);
  enc.set_value(725);
  EXPECT_EQ(enc.value(), 5);
}

TEST(EncoderInput, WrapLikeComKilohertz) {
  auto enc = make(wrapping(0, 1000, 25));
  enc.set_value(975);
  EXPECT_EQ(enc.on_up(0), 0);
  EXPECT_EQ(enc.on_down(5), 975);
}

EncoderParams accelerated() {
  EncoderParams p;
  p.accel = table({{2, 1}, {10, 5}});  // <= 2 detents/s: x1; >= 10/s: x5
  return p;
}

TEST(EncoderInput, AccelerationGrowsWithTheDetentRate) {
  auto enc = make(accelerated());
  enc.on_up(0.0);  // first detent: rate 0, x1
  EXPECT_EQ(enc.value(), 1);
  enc.on_up(1.0);  // 1 detent/s: x1
  EXPECT_EQ(enc.value(), 2);
  enc.on_up(1.1);  // 10 detents/s: x5
  EXPECT_NEAR(enc.value(), 7, 1e-9);
  enc.on_up(1.25);  // 6.67/s: 1 + 4 * (6.67 - 2) / 8 = 3.33
  EXPECT_NEAR(enc.value(), 7 + 1 + 4 * (1 / 0.15 - 2) / 8, 1e-9);
}

TEST(EncoderInput, AccelerationDecaysWhenTheKnobStops) {
  auto enc = make(accelerated());
  double t = 0;
  for (int i = 0; i < 10; ++i) enc.on_up(t += 0.05);  // 20 detents/s
  EXPECT_NEAR(enc.rate(t), 20, 1e-6);
  EXPECT_LT(enc.rate(t + 1), 1.01);  // resting: the rate falls
  double before = enc.value();
  enc.on_up(t + 2);  // after a pause: slow again, no "stuck fast"
  EXPECT_NEAR(enc.value() - before, 1, 1e-9);
}

TEST(EncoderInput, ReversalResetsTheRate) {
  auto enc = make(accelerated());
  enc.on_up(0);
  enc.on_up(0.05);
  enc.on_up(0.1);
  double before = enc.value();
  enc.on_down(0.15);  // fast, but the other way: x1
  EXPECT_NEAR(before - enc.value(), 1, 1e-9);
}

TEST(EncoderInput, ValidateRejectsBadDetentAndWrapWithoutLimits) {
  EncoderParams p;
  p.detent = 3;
  auto err = EncoderInput::validate(p);
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("1, 2 or 4"), std::string::npos) << *err;
  p = {};
  p.wrap = true;
  EXPECT_TRUE(EncoderInput::validate(p));
  p = {};
  p.step = 0;
  EXPECT_TRUE(EncoderInput::validate(p));
}

}  // namespace
}  // namespace pb
