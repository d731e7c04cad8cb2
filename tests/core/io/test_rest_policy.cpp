// What an output does while a value it depends on is not fresh (core/io/rest_policy).
#include "io/rest_policy.hpp"

#include <gtest/gtest.h>

namespace pb {
namespace {

TEST(RestPolicy, AllFreshTracksAndStoppingParksWhatever) {
  EXPECT_EQ(rest_action({.all_fresh = true}), RestAction::track);
  EXPECT_EQ(rest_action({.stopping = true, .all_fresh = true}), RestAction::park);
  EXPECT_EQ(rest_action({.stopping = true, .hold_when_stale = true}), RestAction::park);
}

TEST(RestPolicy, NotFreshParksUnlessOnStaleHold) {
  EXPECT_EQ(rest_action({}), RestAction::park);
  EXPECT_EQ(rest_action({.any_stale = true}), RestAction::park);
  EXPECT_EQ(rest_action({.any_stale = true, .hold_when_stale = true}), RestAction::hold);
}

// After a reload the new drivers' first samples are on their way: an output holds where the
// previous panel left it, unless something it reads went stale (that is news, not a reload).
TEST(RestPolicy, TheReloadGraceHoldsOnlyWhatIsNotMeasuredYet) {
  EXPECT_EQ(rest_action({.in_reload_grace = true}), RestAction::hold);
  EXPECT_EQ(rest_action({.any_stale = true, .in_reload_grace = true}), RestAction::park);
  EXPECT_EQ(rest_action({.all_fresh = true, .in_reload_grace = true}), RestAction::track);
}

}  // namespace
}  // namespace pb
