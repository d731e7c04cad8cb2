// Coalescing: each given dataref at most once per min_period, the latest state always last.
#include <gtest/gtest.h>

#include "links/mqtt/give_pacer.hpp"

namespace pb::mqtt {
namespace {

using namespace std::chrono_literals;
using Clock = GivePacer::Clock;

TEST(GivePacer, AFirstMarkIsDueAtOnce) {
  GivePacer p(50ms);
  p.reset(3);
  const auto t0 = Clock::now();
  EXPECT_TRUE(p.mark(1));
  EXPECT_TRUE(p.pending(1));
  EXPECT_EQ(p.take_due(t0), std::vector<std::size_t>{1});
  EXPECT_FALSE(p.pending(1));
  EXPECT_FALSE(p.next_due());
  EXPECT_EQ(p.last_sent(1), t0);
}

TEST(GivePacer, MarksWithinThePeriodAreHeldAndCoalescedIntoOne) {
  GivePacer p(50ms);
  p.reset(1);
  const auto t0 = Clock::now();
  p.mark(0);
  ASSERT_EQ(p.take_due(t0).size(), 1u);
  EXPECT_TRUE(p.mark(0));
  EXPECT_FALSE(p.mark(0));  // replaced: coalesced
  EXPECT_FALSE(p.mark(0));
  EXPECT_TRUE(p.take_due(t0 + 10ms).empty());
  EXPECT_EQ(p.next_due(), t0 + 50ms);
  EXPECT_TRUE(p.take_due(t0 + 49ms).empty());
  EXPECT_EQ(p.take_due(t0 + 50ms), std::vector<std::size_t>{0});  // once, for the three marks
  EXPECT_FALSE(p.any_pending());
}

TEST(GivePacer, SlotsAreDueInMarkOrderAndIndependently) {
  GivePacer p(100ms);
  p.reset(3);
  const auto t0 = Clock::now();
  p.mark(2);
  ASSERT_EQ(p.take_due(t0).size(), 1u);  // 2 sent at t0
  p.mark(0);
  p.mark(2);
  p.mark(1);
  EXPECT_EQ(p.take_due(t0 + 1ms), (std::vector<std::size_t>{0, 1}));  // 2 is held
  EXPECT_EQ(p.next_due(), t0 + 100ms);
  EXPECT_EQ(p.take_due(t0 + 100ms), std::vector<std::size_t>{2});
}

TEST(GivePacer, ASendOutsideStartsThePeriodAndClearsThePendingMark) {
  GivePacer p(100ms);
  p.reset(1);
  const auto t0 = Clock::now();
  p.mark(0);
  p.note_sent(0, t0);  // the re-send on connect carried it
  EXPECT_FALSE(p.pending(0));
  EXPECT_TRUE(p.take_due(t0 + 200ms).empty());
  p.mark(0);
  EXPECT_TRUE(p.take_due(t0 + 50ms).empty());
  EXPECT_EQ(p.take_due(t0 + 100ms), std::vector<std::size_t>{0});
}

TEST(GivePacer, ZeroPeriodSendsEveryTurn) {
  GivePacer p(0ms);
  p.reset(1);
  const auto t0 = Clock::now();
  for (int i = 0; i < 5; ++i) {
    p.mark(0);
    EXPECT_EQ(p.take_due(t0).size(), 1u);
  }
}

TEST(GivePacer, OutOfRangeSlotsAreIgnored) {
  GivePacer p(0ms);
  p.reset(1);
  EXPECT_FALSE(p.mark(5));
  EXPECT_FALSE(p.pending(5));
  EXPECT_FALSE(p.last_sent(5));
}

}  // namespace
}  // namespace pb::mqtt
