// What a sample of one of an input's channels means (core/io/input_roles): press edges, and
// when an input is measured again after an outage.
#include "io/input_roles.hpp"

#include <gtest/gtest.h>

namespace pb {
namespace {

TEST(InputRoles, AnEdgeIsAPressThatWasNotThereBefore) {
  InputRoles r(1, false);
  auto s = r.on_sample(0, 1);
  EXPECT_TRUE(s.press);
  EXPECT_TRUE(s.edge);
  s = r.on_sample(0, 1);
  EXPECT_TRUE(s.press);
  EXPECT_FALSE(s.edge) << "held down: no second press";
  s = r.on_sample(0, 0);
  EXPECT_FALSE(s.press);
  EXPECT_FALSE(s.edge);
  EXPECT_TRUE(r.on_sample(0, 0.5).edge) << "any non-zero value presses";
}

TEST(InputRoles, ASelectorIsMeasuredOnceEveryPositionReportedSinceTheOutage) {
  InputRoles r(3, false);
  EXPECT_FALSE(r.measured());
  EXPECT_FALSE(r.on_sample(0, 0).completes);
  EXPECT_FALSE(r.on_sample(0, 1).completes) << "the same position twice counts once";
  EXPECT_FALSE(r.on_sample(2, 0).completes);
  EXPECT_TRUE(r.on_sample(1, 0).completes);
  EXPECT_TRUE(r.measured());
  EXPECT_FALSE(r.on_sample(1, 1).completes) << "measured already";
  r.outage();
  EXPECT_FALSE(r.measured());
  EXPECT_FALSE(r.on_sample(0, 1).completes);
  EXPECT_FALSE(r.on_sample(1, 0).completes);
  EXPECT_TRUE(r.on_sample(2, 0).completes);
}

TEST(InputRoles, AHeldInputIsNeverWaitingForAMeasurement) {
  InputRoles r(2, true);
  EXPECT_FALSE(r.on_sample(0, 1).completes);
  EXPECT_FALSE(r.on_sample(1, 1).completes);
  EXPECT_TRUE(r.on_sample(1, 0).press == false);
}

// A rotary selector of more positions than an encoder has lines: each its own edge.
TEST(InputRoles, ManyPositionsEachHaveTheirOwnEdge) {
  InputRoles r(8, false);
  for (std::uint32_t p = 0; p < 8; ++p) EXPECT_TRUE(r.on_sample(p, 1).edge) << p;
  for (std::uint32_t p = 0; p < 8; ++p) EXPECT_FALSE(r.on_sample(p, 1).edge) << p;
}

TEST(InputRoles, AFollowingToggleKeepsTheSimsStateExceptOnAPress) {
  EXPECT_TRUE(follower_keeps_sims_state(true, true, false));
  EXPECT_FALSE(follower_keeps_sims_state(true, true, true));
  EXPECT_FALSE(follower_keeps_sims_state(false, true, false)) << "no link: the panel's own state";
  EXPECT_FALSE(follower_keeps_sims_state(true, false, false)) << "a momentary switch is the hardware's position";
}

}  // namespace
}  // namespace pb
