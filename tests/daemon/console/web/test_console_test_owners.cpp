// TestOwners with made-up times on the runtime's clock: a page holds an output while it moves
// it, another page is refused, the Leave button and the page closing give back only its own
// outputs, and a test with no move for 60 s ends (not at 59.999 s); a set zero counts as a
// move; the next wake-up is when the oldest move goes idle.
#include "daemon/console/web/console_test_owners.hpp"

#include <gtest/gtest.h>

#include "daemon/console/web/web_console.hpp"

namespace pb::daemon {
namespace {

using Outputs = std::vector<std::size_t>;

TEST(TestOwners, APageHoldsWhatItMovesAndAnotherIsRefused) {
  TestOwners t(60);
  EXPECT_FALSE(t.move(0, 1, 10.0));
  EXPECT_TRUE(t.holds(0, 1));
  EXPECT_EQ(t.holder(0), 1u);
  const auto refused = t.move(0, 2, 11.0);
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("another console"), std::string::npos);
  EXPECT_FALSE(t.holds(0, 2));
  EXPECT_FALSE(t.touch(0, 2, 12.0));   // nor may it set zero there
  EXPECT_FALSE(t.release(0, 2));       // nor give it back
  EXPECT_TRUE(t.holds(0, 1));
  EXPECT_FALSE(t.move(1, 2, 12.0));    // another output is free
  EXPECT_EQ(t.holder(1), 2u);
}

TEST(TestOwners, LeavingAndClosingGiveBackOnlyThePagesOwnOutputs) {
  TestOwners t(60);
  t.move(0, 1, 0);
  t.move(1, 1, 0);
  t.move(2, 2, 0);
  EXPECT_TRUE(t.release(1, 1));  // the Leave button
  EXPECT_FALSE(t.release(1, 1)); // once
  EXPECT_EQ(t.release_client(1), Outputs{0});  // the page closed
  EXPECT_FALSE(t.holder(0));
  EXPECT_EQ(t.holder(2), 2u);
  EXPECT_EQ(t.release_client(7), Outputs{});  // a page that held nothing
  EXPECT_EQ(t.release_all(), Outputs{2});
  EXPECT_TRUE(t.empty());
}

TEST(TestOwners, ATestEndsAfterSixtySecondsWithNoMove) {
  EXPECT_EQ(WebConsoleOptions{}.test_idle, 60.0);  // the default of web: { test_idle }
  TestOwners t(WebConsoleOptions{}.test_idle);
  t.move(0, 1, 100.0);
  t.move(1, 2, 100.0);
  EXPECT_EQ(t.next_idle(), 160.0);
  t.move(0, 1, 130.0);  // moved again: its 60 s start again
  t.touch(1, 2, 120.0); // a set zero is a move too
  EXPECT_EQ(t.next_idle(), 180.0);
  EXPECT_EQ(t.release_idle(179.999), Outputs{});
  EXPECT_EQ(t.release_idle(180.0), Outputs{1});
  EXPECT_EQ(t.next_idle(), 190.0);
  EXPECT_EQ(t.release_idle(189.999), Outputs{});
  EXPECT_EQ(t.release_idle(250.0), Outputs{0});
  EXPECT_FALSE(t.next_idle());
}

TEST(TestOwners, AReloadForgetsTheHoldersWithoutEndingAnything) {
  TestOwners t(60);
  t.move(3, 1, 0);
  t.forget();
  EXPECT_TRUE(t.empty());
  EXPECT_EQ(t.release_client(1), Outputs{});
  EXPECT_FALSE(t.move(3, 2, 1));  // free for any page
}

}  // namespace
}  // namespace pb::daemon
