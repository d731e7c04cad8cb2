// The step planner against a fake clock: speed and acceleration bounds between consecutive
// steps, exact arrival, re-planning, backlash, homing and the coils.
#include "io/stepper_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pb {
namespace {

using namespace std::chrono_literals;
using Nanos = std::chrono::nanoseconds;

struct Taken {
  Nanos at;
  int direction;
};

// Drives the planner as the driver thread does, with a fake clock that jumps to each step.
struct Rig {
  StepperMotion m;
  Nanos now{1s};
  std::vector<Taken> steps;

  static StepperParams checked(StepperParams p) {
    EXPECT_FALSE(StepperMotion::validate(p));
    return p;
  }
  explicit Rig(StepperParams p) : m(checked(std::move(p))) {}

  // Runs until rest or until `until` (fake time); returns the steps taken.
  std::size_t run(Nanos until = Nanos::max()) {
    const auto before = steps.size();
    for (;;) {
      auto n = m.next_step(now);
      if (n.kind == StepperMotion::Kind::rest) break;
      if (n.when > until) break;
      EXPECT_GE(n.when, now);
      now = n.when;
      if (n.kind == StepperMotion::Kind::step) {
        m.step_taken(now);
        steps.push_back({now, n.direction});
      }
    }
    return steps.size() - before;
  }
  // Runs `count` steps at most.
  void run_steps(std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      auto n = m.next_step(now);
      ASSERT_EQ(n.kind, StepperMotion::Kind::step);
      now = n.when;
      m.step_taken(now);
      steps.push_back({now, n.direction});
    }
  }
};

StepperParams params() {
  StepperParams p;
  p.max_speed = 1500;
  p.accel = 4500;
  p.range = 945;
  p.home_speed = 300;
  p.home_margin = 95;
  return p;
}

StepperMotion::Nanos interval(const std::vector<Taken>& s, std::size_t i) { return s[i].at - s[i - 1].at; }
double speed(const std::vector<Taken>& s, std::size_t i) { return 1e9 / static_cast<double>(interval(s, i).count()); }

// Every pair of consecutive steps: under max speed; squared speed changes by at most 2*accel;
// a reversal only from and to the floor speed.
void expect_within_limits(const std::vector<Taken>& s, const StepperParams& p) {
  const double tol = 1.001;
  const double v0 = std::min(std::sqrt(2 * p.accel), p.max_speed);
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double v = speed(s, i);
    ASSERT_LE(v, p.max_speed * tol) << "step " << i;
    if (s[i].direction != s[i - 1].direction) {
      ASSERT_LE(v, v0 * tol) << "reversal at speed, step " << i;
      if (i >= 2) {
        ASSERT_LE(speed(s, i - 1), v0 * tol) << "reversal at speed, step " << i;
      }
    } else if (i >= 2 && s[i - 1].direction == s[i - 2].direction) {
      ASSERT_LE(std::abs(v * v - speed(s, i - 1) * speed(s, i - 1)), 2 * p.accel * tol) << "step " << i;
    }
  }
}

TEST(StepperMotion, LongMoveRampsToMaxSpeedAndStopsExactlyOnTarget) {
  Rig r(params());
  r.m.set_position(0);
  r.m.set_target(900);
  EXPECT_EQ(r.run(), 900u);
  EXPECT_EQ(r.m.position(), 900);
  EXPECT_TRUE(r.m.at_rest());
  expect_within_limits(r.steps, r.m.params());
  double fastest = 0;
  for (std::size_t i = 1; i < r.steps.size(); ++i) fastest = std::max(fastest, speed(r.steps, i));
  EXPECT_NEAR(fastest, 1500, 1.0);
  // It decelerated: the last step is no faster than the floor speed sqrt(2 * accel).
  EXPECT_LE(speed(r.steps, r.steps.size() - 1), std::sqrt(2 * 4500.0) * 1.001);
  // The trapezoid: ramp up over v^2 / (2a) = 250 steps, cruise, ramp down.
  EXPECT_LT(speed(r.steps, 100), 1400);
  EXPECT_NEAR(speed(r.steps, 450), 1500, 1.0);
  EXPECT_LT(speed(r.steps, 800), 1400);
}

TEST(StepperMotion, ShortMovesAndDownwardMovesReachTheTarget) {
  Rig r(params());
  r.m.set_position(500);
  for (int target : {501, 499, 520, 10, 11, 945, 0}) {
    r.m.set_target(target);
    const int before = r.m.position();
    EXPECT_EQ(r.run(), static_cast<std::size_t>(std::abs(target - before))) << target;
    EXPECT_EQ(r.m.position(), target);
  }
  expect_within_limits(r.steps, r.m.params());
}

TEST(StepperMotion, TargetIsClampedToTheRange) {
  Rig r(params());
  r.m.set_position(0);
  r.m.set_target(5000);
  r.run();
  EXPECT_EQ(r.m.position(), 945);
  r.m.set_target(-3);
  r.run();
  EXPECT_EQ(r.m.position(), 0);
}

TEST(StepperMotion, FurtherTargetMidMoveContinuesWithoutStopping) {
  Rig r(params());
  r.m.set_position(0);
  r.m.set_target(600);
  r.run_steps(340);  // cruising (from step 250), about to brake for 600
  r.m.set_target(900);
  r.run();
  EXPECT_EQ(r.m.position(), 900);
  EXPECT_EQ(r.steps.size(), 900u);
  expect_within_limits(r.steps, r.m.params());
  for (std::size_t i = 260; i < 640; ++i) ASSERT_GT(speed(r.steps, i), 1490) << "slowed down at step " << i;
}

TEST(StepperMotion, TargetBehindMidMoveBrakesOvershootsAndComesBack) {
  Rig r(params());
  r.m.set_position(0);
  r.m.set_target(800);
  r.run_steps(400);  // cruising at 1500 steps/s
  r.m.set_target(100);
  r.run();
  EXPECT_EQ(r.m.position(), 100);
  expect_within_limits(r.steps, r.m.params());
  int highest = 0, pos = 0;
  for (const auto& s : r.steps) highest = std::max(highest, pos += s.direction);
  // Braking from 1500 steps/s takes v^2 / (2a) = 250 steps: past 400, but not past 800.
  EXPECT_GE(highest, 640);
  EXPECT_LE(highest, 800);
  EXPECT_EQ(r.steps.size(), static_cast<std::size_t>(highest + (highest - 100)));
}

TEST(StepperMotion, NearerTargetThanStoppingDistanceOvershootsOnlyAsFarAsNeeded) {
  Rig r(params());
  r.m.set_position(0);
  r.m.set_target(945);
  r.run_steps(300);
  r.m.set_target(310);
  r.run();
  EXPECT_EQ(r.m.position(), 310);
  expect_within_limits(r.steps, r.m.params());
}

TEST(StepperMotion, TargetChangesEveryFewStepsStayWithinLimits) {
  Rig r(params());
  r.m.set_position(400);
  const int targets[] = {900, 100, 600, 590, 0, 945, 450, 460, 300};
  for (int t : targets) {
    r.m.set_target(t);
    for (int k = 0; k < 37; ++k) {
      auto n = r.m.next_step(r.now);
      if (n.kind != StepperMotion::Kind::step) break;
      r.now = n.when;
      r.m.step_taken(r.now);
      r.steps.push_back({r.now, n.direction});
    }
  }
  r.m.set_target(333);
  r.run();
  EXPECT_EQ(r.m.position(), 333);
  expect_within_limits(r.steps, r.m.params());
}

TEST(StepperMotion, LateStepsNeverMakeTheNextOneCloser) {
  // The driver thread was late: the next interval counts from when the step really happened.
  Rig r(params());
  r.m.set_position(0);
  r.m.set_target(100);
  r.run_steps(50);
  auto n = r.m.next_step(r.now);
  const auto late = n.when + 3ms;
  r.m.step_taken(late);
  auto next = r.m.next_step(late);
  EXPECT_GE(next.when - late, Nanos(std::llround(1e9 / 1500)) - 1ns);
}

TEST(StepperMotion, BacklashAddsExactlyItsStepsOnReversalOnly) {
  auto p = params();
  p.backlash = 4;
  Rig r(p);
  r.m.set_position(100);  // slack taken up toward zero
  r.m.set_target(200);
  EXPECT_EQ(r.run(), 104u);  // reversal from the slack's side
  EXPECT_EQ(r.m.position(), 200);
  // The slack steps are part of one ramp: no stop and restart on the way (only the first and
  // last steps of the move are as slow as v0).
  const double v0 = std::sqrt(2 * p.accel);
  int slow = 0;
  for (std::size_t i = 1; i < r.steps.size(); ++i) slow += speed(r.steps, i) <= v0 * 1.001;
  EXPECT_EQ(slow, 1);  // the last one (the first has no interval before it)
  r.m.set_target(250);
  EXPECT_EQ(r.run(), 50u);  // same direction: no extra steps
  r.m.set_target(150);
  EXPECT_EQ(r.run(), 104u);
  EXPECT_EQ(r.m.position(), 150);
  r.m.set_target(140);
  EXPECT_EQ(r.run(), 10u);
  expect_within_limits(r.steps, p);
}

TEST(StepperMotion, ReversalDuringSlackTakeUpNeedsOnlyThePartTaken) {
  auto p = params();
  p.backlash = 6;
  Rig r(p);
  r.m.set_position(100);
  r.m.set_target(110);
  r.run_steps(1);  // one of the six slack steps, at the floor speed: it can stop at once
  EXPECT_EQ(r.m.slack(), 1);
  EXPECT_EQ(r.m.position(), 100);
  r.m.set_target(95);
  r.run();
  EXPECT_EQ(r.m.position(), 95);
  EXPECT_EQ(r.steps.size(), 1u + 1u + 5u);
}

TEST(StepperMotion, HomingDrivesRangePlusMarginTowardZeroThenGoesToTheTarget) {
  Rig r(params());
  EXPECT_FALSE(r.m.homed());
  r.m.set_target(30);  // kept during homing
  r.m.home();
  EXPECT_TRUE(r.m.homing());
  r.run();
  ASSERT_EQ(r.steps.size(), 945u + 95u + 30u);
  for (std::size_t i = 0; i < 1040; ++i) ASSERT_EQ(r.steps[i].direction, -1) << i;
  for (std::size_t i = 1040; i < r.steps.size(); ++i) ASSERT_EQ(r.steps[i].direction, 1) << i;
  for (std::size_t i = 1; i < 1040; ++i) ASSERT_LE(speed(r.steps, i), 300 * 1.001) << i;
  EXPECT_TRUE(r.m.homed());
  EXPECT_FALSE(r.m.homing());
  EXPECT_EQ(r.m.position(), 30);
  expect_within_limits(r.steps, r.m.params());
}

TEST(StepperMotion, HomeWhileMovingStopsFirst) {
  Rig r(params());
  r.m.set_position(0);
  r.m.set_target(900);
  r.run_steps(300);
  r.m.home();
  EXPECT_TRUE(r.m.homed());  // still known until the homing run starts
  r.run();
  EXPECT_TRUE(r.m.homed());
  EXPECT_EQ(r.m.position(), 900);  // the target outlives the homing run
  std::size_t down = 0;
  for (const auto& s : r.steps) down += s.direction < 0;
  EXPECT_EQ(down, 1040u);  // the move braked going up, then homed the whole way
  expect_within_limits(r.steps, r.m.params());
}

TEST(StepperMotion, CoilsGoOffIdleOffAfterTheLastStep) {
  auto p = params();
  p.idle_off = 1s;
  Rig r(p);
  r.m.set_position(0);
  EXPECT_FALSE(r.m.coils_on());
  r.m.set_target(10);
  r.run(r.now + 500ms);  // the move, then stops at the wait for idle_off
  ASSERT_EQ(r.steps.size(), 10u);
  EXPECT_TRUE(r.m.coils_on());
  const auto last = r.steps.back().at;
  auto n = r.m.next_step(last + 500ms);
  EXPECT_EQ(n.kind, StepperMotion::Kind::wait);
  EXPECT_EQ(n.when, last + 1s);
  EXPECT_TRUE(r.m.coils_on());
  n = r.m.next_step(last + 1s - 1ns);
  EXPECT_TRUE(r.m.coils_on());
  n = r.m.next_step(last + 1s);
  EXPECT_EQ(n.kind, StepperMotion::Kind::rest);
  EXPECT_FALSE(r.m.coils_on());
  EXPECT_EQ(r.m.position(), 10);
}

TEST(StepperMotion, WithoutIdleOffCoilsStayOn) {
  Rig r(params());
  r.m.set_position(0);
  r.m.set_target(10);
  r.run();
  EXPECT_EQ(r.m.next_step(r.now + 1h).kind, StepperMotion::Kind::rest);
  EXPECT_TRUE(r.m.coils_on());
}

TEST(StepperMotion, ReleaseTurnsCoilsOffAtRestAndAfterAMoveEnds) {
  Rig r(params());
  r.m.set_position(0);
  r.m.set_target(10);
  r.run();
  r.m.release();
  EXPECT_EQ(r.m.next_step(r.now).kind, StepperMotion::Kind::rest);
  EXPECT_FALSE(r.m.coils_on());
  EXPECT_EQ(r.m.position(), 10);

  r.m.set_target(100);
  r.run_steps(20);
  r.m.release();  // mid-move: the move ends first, so the position stays known
  EXPECT_TRUE(r.m.coils_on());
  r.run();
  EXPECT_EQ(r.m.position(), 100);
  EXPECT_FALSE(r.m.coils_on());
}

TEST(StepperMotion, HaltMidMoveLeavesThePositionUnknownUntilHomed) {
  Rig r(params());
  r.m.set_position(0);
  r.m.set_target(500);
  r.run_steps(100);
  r.m.halt();
  EXPECT_FALSE(r.m.homed());
  EXPECT_EQ(r.m.speed(), 0);
  r.m.home();  // from rest at once: the first homing step is as slow as a start
  const auto before = r.steps.size();
  r.run();
  EXPECT_EQ(r.steps[before].direction, -1);
  EXPECT_LE(speed(r.steps, before), std::sqrt(2 * 4500.0) * 1.001);
  EXPECT_TRUE(r.m.homed());
  EXPECT_EQ(r.m.position(), 500);
  EXPECT_EQ(r.steps.size() - before, 1040u + 500u);
}

TEST(StepperMotion, ValidateNamesTheBadParameter) {
  auto p = params();
  p.accel = 0;
  EXPECT_NE(StepperMotion::validate(p)->find("accel"), std::string::npos);
  p = params();
  p.backlash = -1;
  EXPECT_NE(StepperMotion::validate(p)->find("backlash"), std::string::npos);
  EXPECT_FALSE(StepperMotion::validate(params()));
}

}  // namespace
}  // namespace pb
