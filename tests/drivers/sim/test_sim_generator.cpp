// The sim device's generators: pure functions of time.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "drivers/sim/sim_generator.hpp"

namespace pb::sim {
namespace {

GeneratorSpec gen(GeneratorKind k, double min = 0, double max = 10, double period = 4) {
  GeneratorSpec g;
  g.kind = k;
  g.min = min;
  g.max = max;
  g.period = period;
  return g;
}

TEST(SimGenerator, SineStartsAtMinAndPeaksAtHalfPeriod) {
  auto g = gen(GeneratorKind::sine);
  EXPECT_NEAR(generate(g, 0), 0, 1e-12);
  EXPECT_NEAR(generate(g, 1), 5, 1e-12);
  EXPECT_NEAR(generate(g, 2), 10, 1e-12);
  EXPECT_NEAR(generate(g, 4), 0, 1e-9);
  g.phase = 0.5;
  EXPECT_NEAR(generate(g, 0), 10, 1e-12);
}

TEST(SimGenerator, SquareIsMinThenMax) {
  auto g = gen(GeneratorKind::square);
  EXPECT_EQ(generate(g, 0), 0);
  EXPECT_EQ(generate(g, 1.99), 0);
  EXPECT_EQ(generate(g, 2), 10);
  EXPECT_EQ(generate(g, 4.5), 0);
}

// A square wave wakes the loop only at its edges (as a GPIO line's edge would), just after each,
// so the value there is already the new one; following next_change from the start visits every
// edge once and sees the value flip at each (with a phase too, and many periods in, where
// t / period rounds).
TEST(SimGenerator, SquareWakesJustAfterEachEdgeAndNowhereElse) {
  for (const double phase : {0.0, 0.3}) {
    auto g = gen(GeneratorKind::square);  // period 4: an edge every 2 s
    g.phase = phase;
    double t = 0;
    double value = generate(g, t);
    for (int edge = 0; edge < 2000; ++edge) {
      const auto next = next_change(g, t, 1000);
      ASSERT_TRUE(next.has_value());
      const double expected_edge = (std::floor(2 * (t / 4 + phase)) + 1) / 2;  // in cycles
      EXPECT_NEAR(*next, (expected_edge - phase) * 4, 2e-6) << "edge " << edge << ", phase " << phase;
      EXPECT_GT(*next, t);
      EXPECT_NE(generate(g, *next), value) << "the value flips at edge " << edge << ", phase " << phase;
      EXPECT_EQ(generate(g, *next - 2e-6), value) << "and not before it";
      value = generate(g, *next);
      t = *next;
    }
  }
}

// quiet_until (issue 28): from t until then, the value and the next change are what they are at
// t, so a report in between may skip the channel. Swept over many moments of square waves (with
// a phase, many periods in) and steps; the quiet spell ends at most 2 us before the change (a
// skip that is not vacuous), and the kinds that move at the device rate are never quiet.
TEST(SimGenerator, QuietUntilHoldsTheValueAndTheNextChange) {
  std::vector<GeneratorSpec> gens;
  for (const double phase : {0.0, 0.3}) {
    auto g = gen(GeneratorKind::square, 0, 1, 3);
    g.phase = phase;
    gens.push_back(g);
  }
  GeneratorSpec steps;
  steps.kind = GeneratorKind::steps;
  steps.steps = {{0, 1}, {1, 5}, {3, 7}, {3.5, 2}};
  gens.push_back(steps);
  for (const auto& g : gens) {
    for (double t0 = 0; t0 < 600; t0 += 0.0737) {
      const double q = quiet_until(g, t0);
      ASSERT_GE(q, t0);
      const auto next = next_change(g, t0, 1000);
      if (!next) {
        EXPECT_EQ(q, std::numeric_limits<double>::infinity()) << "no change ahead: quiet for ever";
        continue;
      }
      EXPECT_GE(q, *next - 3e-6) << "t0 " << t0 << ": quiet up to the change";
      EXPECT_LE(q, *next) << "t0 " << t0;
      for (const double f : {0.0, 0.25, 0.5, 0.999, 0.999999}) {
        const double t = t0 + f * (q - t0);
        if (!(t < q)) continue;
        ASSERT_EQ(generate(g, t), generate(g, t0)) << "t0 " << t0 << ", t " << t;
        ASSERT_EQ(next_change(g, t, 1000), next) << "t0 " << t0 << ", t " << t;
      }
    }
  }
  auto sine = gen(GeneratorKind::sine);
  EXPECT_EQ(quiet_until(sine, 1.5), 1.5) << "moves at the device rate: never quiet";
  auto noise = gen(GeneratorKind::noise);
  EXPECT_EQ(quiet_until(noise, 1.5), 1.5);
  auto ramp = gen(GeneratorKind::ramp, 0, 100, 10);
  EXPECT_EQ(quiet_until(ramp, 2), 2);
  ramp.repeat = false;
  EXPECT_EQ(quiet_until(ramp, 12), std::numeric_limits<double>::infinity()) << "an ended ramp holds";
  auto constant = gen(GeneratorKind::constant);
  EXPECT_EQ(quiet_until(constant, 0), std::numeric_limits<double>::infinity());
}

TEST(SimGenerator, RampRepeatsOrHolds) {
  auto g = gen(GeneratorKind::ramp, 0, 100, 10);
  EXPECT_NEAR(generate(g, 2.5), 25, 1e-12);
  EXPECT_NEAR(generate(g, 12.5), 25, 1e-9);
  g.repeat = false;
  EXPECT_NEAR(generate(g, 12.5), 100, 1e-12);
  EXPECT_FALSE(next_change(g, 12.5, 100).has_value());  // done: no more timer
}

TEST(SimGenerator, StepsHoldEachValueFromItsTime) {
  GeneratorSpec g;
  g.kind = GeneratorKind::steps;
  g.steps = {{0, 1}, {1, 5}, {3, 7}};
  EXPECT_EQ(generate(g, 0.5), 1);
  EXPECT_EQ(generate(g, 1), 5);
  EXPECT_EQ(generate(g, 10), 7);
  EXPECT_EQ(next_change(g, 0.5, 100), 1.0);  // wakes exactly at the next step
  EXPECT_EQ(next_change(g, 1.0, 100), 3.0);
  EXPECT_FALSE(next_change(g, 3.0, 100).has_value());
}

TEST(SimGenerator, NoiseStaysInRangeAndRepeatsForTheSameSeed) {
  auto g = gen(GeneratorKind::noise, -2, 2);
  bool varied = false;
  for (int i = 0; i < 1000; ++i) {
    const double v = generate(g, i * 0.01);
    EXPECT_GE(v, -2);
    EXPECT_LE(v, 2);
    EXPECT_EQ(v, generate(g, i * 0.01));
    varied = varied || v != generate(g, 0);
  }
  EXPECT_TRUE(varied);
}

TEST(SimGenerator, StaticKindsNeedNoTimer) {
  GeneratorSpec c;
  c.kind = GeneratorKind::constant;
  c.value = 3;
  EXPECT_EQ(generate(c, 99), 3);
  EXPECT_FALSE(next_change(c, 0, 100).has_value());
  auto s = gen(GeneratorKind::sine);
  EXPECT_NEAR(*next_change(s, 1.0, 100), 1.01, 1e-12);
  s.rate_hz = 10;
  EXPECT_NEAR(*next_change(s, 1.0, 100), 1.1, 1e-12);
}

}  // namespace
}  // namespace pb::sim
