// Latest value wins, write on change, min_period, retry delay, rewrite after reconnect.
#include <gtest/gtest.h>

#include "drivers/modbus/write_queue.hpp"

namespace pb::modbus {
namespace {

using namespace std::chrono_literals;
using Clock = WriteQueue::Clock;

RawValue v(std::uint16_t w) {
  RawValue r;
  r.count = 1;
  r.words[0] = w;
  return r;
}

const Clock::time_point t0 = Clock::time_point(100s);  // a fake clock: plain time points

TEST(WriteQueue, NothingIsDueBeforeAValueIsSet) {
  WriteQueue q({0ms});
  EXPECT_TRUE(q.due(t0).empty());
  EXPECT_FALSE(q.next_due());
}

TEST(WriteQueue, LatestValueWins) {
  WriteQueue q({0ms});
  q.set(0, v(1));
  q.set(0, v(2));
  q.set(0, v(3));
  ASSERT_EQ(q.due(t0), (std::vector<std::size_t>{0}));
  EXPECT_EQ(q.desired(0), v(3));
}

TEST(WriteQueue, UnchangedValueIsNotWrittenAgain) {
  WriteQueue q({0ms});
  q.set(0, v(5));
  q.written(0, v(5), t0);
  q.set(0, v(5));
  EXPECT_TRUE(q.due(t0 + 1s).empty());
}

TEST(WriteQueue, ValueThatChangesBackBeforeTheWriteNeedsNoWrite) {
  WriteQueue q({0ms});
  q.set(0, v(5));
  q.written(0, v(5), t0);
  q.set(0, v(6));
  q.set(0, v(5));
  EXPECT_FALSE(q.pending(0));
}

TEST(WriteQueue, MinPeriodThrottlesAndTheLatestValueFollows) {
  WriteQueue q({50ms});
  q.set(0, v(1));
  q.written(0, v(1), t0);
  q.set(0, v(2));
  q.set(0, v(3));
  EXPECT_TRUE(q.due(t0 + 49ms).empty());
  EXPECT_EQ(*q.next_due(), t0 + 50ms);
  ASSERT_EQ(q.due(t0 + 50ms).size(), 1u);
  EXPECT_EQ(q.desired(0), v(3));
}

TEST(WriteQueue, ValueSupersededDuringTheWriteStaysPending) {
  WriteQueue q({0ms});
  q.set(0, v(1));
  const auto sent = q.desired(0);
  q.set(0, v(2));  // arrives while the worker is writing v(1)
  q.written(0, sent, t0);
  EXPECT_TRUE(q.pending(0));
  EXPECT_EQ(q.desired(0), v(2));
}

TEST(WriteQueue, FailedWriteRetriesAfterTheDelay) {
  WriteQueue q({0ms});
  q.set(0, v(1));
  q.failed(0, t0, 100ms);
  EXPECT_TRUE(q.due(t0 + 99ms).empty());
  EXPECT_EQ(q.due(t0 + 100ms).size(), 1u);
}

TEST(WriteQueue, AfterReconnectEveryOutputWithAValueIsWrittenAgain) {
  WriteQueue q({0ms, 0ms, 0ms});
  q.set(0, v(1));
  q.set(2, v(3));
  q.written(0, v(1), t0);
  q.written(2, v(3), t0);
  EXPECT_TRUE(q.due(t0).empty());
  q.forget_device();
  EXPECT_EQ(q.due(t0 + 1ms), (std::vector<std::size_t>{0, 2}));
}

TEST(WriteQueue, SettledIsTheConfirmedValueOnlyWhileNothingNewerWaits) {
  WriteQueue q({0ms});
  EXPECT_FALSE(q.settled(0));
  q.set(0, v(4));
  EXPECT_FALSE(q.settled(0));  // not on the device yet
  q.written(0, v(4), t0);
  EXPECT_EQ(q.settled(0), v(4));
  q.set(0, v(5));
  EXPECT_FALSE(q.settled(0));  // a newer value is pending: it is due, not a filler
  q.written(0, v(5), t0);
  q.forget_device();
  EXPECT_FALSE(q.settled(0));  // after a reconnect nothing is known to be on the device
}

}  // namespace
}  // namespace pb::modbus
