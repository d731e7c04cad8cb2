// Merging neighbouring inputs into few read requests, within limits and gap allowance.
#include <gtest/gtest.h>

#include <numeric>

#include "drivers/modbus/read_planner.hpp"

namespace pb::modbus {
namespace {

ChannelSettings ch(int unit, Table t, int address, ValueType type = ValueType::u16, double hz = 10) {
  ChannelSettings c;
  c.unit = unit;
  c.table = t;
  c.address = address;
  c.type = is_bit_table(t) ? ValueType::boolean : type;
  c.poll_hz = hz;
  return c;
}

std::vector<std::size_t> all(const std::vector<ChannelSettings>& c) {
  std::vector<std::size_t> v(c.size());
  std::iota(v.begin(), v.end(), 0);
  return v;
}

TEST(ReadPlanner, AdjacentRegistersBecomeOneRequest) {
  std::vector<ChannelSettings> c{ch(1, Table::holding, 102), ch(1, Table::holding, 100, ValueType::u32)};
  const auto plan = plan_reads(c, all(c), {});
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_EQ(plan[0].start, 100);
  EXPECT_EQ(plan[0].count, 3);
  EXPECT_EQ(plan[0].channels, (std::vector<std::size_t>{1, 0}));
}

TEST(ReadPlanner, SmallGapIsReadThroughLargeGapSplits) {
  std::vector<ChannelSettings> c{ch(1, Table::holding, 0), ch(1, Table::holding, 9), ch(1, Table::holding, 19)};
  PlanLimits l;
  l.gap_registers = 8;
  const auto plan = plan_reads(c, all(c), l);
  ASSERT_EQ(plan.size(), 2u);  // 1..8 unused (gap 8) merges; 10..18 (gap 9) does not
  EXPECT_EQ(plan[0].count, 10);
  EXPECT_EQ(plan[1].start, 19);
}

TEST(ReadPlanner, ZeroGapMergesOnlyExactNeighbours) {
  std::vector<ChannelSettings> c{ch(1, Table::input, 0), ch(1, Table::input, 1), ch(1, Table::input, 3)};
  PlanLimits l;
  l.gap_registers = 0;
  EXPECT_EQ(plan_reads(c, all(c), l).size(), 2u);
}

TEST(ReadPlanner, RequestsStayWithinTheRegisterLimit) {
  std::vector<ChannelSettings> c;
  for (int a = 0; a < 300; ++a) c.push_back(ch(1, Table::holding, a));
  const auto plan = plan_reads(c, all(c), {});
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(plan[0].count, 125);
  EXPECT_EQ(plan[1].count, 125);
  EXPECT_EQ(plan[2].count, 50);
}

TEST(ReadPlanner, AMultiRegisterValueIsNeverSplit) {
  std::vector<ChannelSettings> c{ch(1, Table::holding, 0, ValueType::u16), ch(1, Table::holding, 3, ValueType::f64)};
  PlanLimits l;
  l.max_registers = 4;
  const auto plan = plan_reads(c, all(c), l);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[1].start, 3);
  EXPECT_EQ(plan[1].count, 4);
}

TEST(ReadPlanner, BitsUseTheBitLimits) {
  std::vector<ChannelSettings> c;
  for (int a = 0; a < 2500; a += 50) c.push_back(ch(1, Table::coil, a));
  const auto plan = plan_reads(c, all(c), {});  // gap 49 bits <= 64
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_LE(plan[0].count, 2000);
}

TEST(ReadPlanner, UnitsTablesAndRatesAreNeverMixed) {
  std::vector<ChannelSettings> c{ch(1, Table::holding, 0), ch(2, Table::holding, 1), ch(1, Table::input, 1),
                                 ch(1, Table::holding, 1, ValueType::u16, 50), ch(1, Table::holding, 2)};
  const auto plan = plan_reads(c, all(c), {});
  ASSERT_EQ(plan.size(), 4u);
  // Order: unit 1 input, unit 1 holding 10 Hz (merged), unit 1 holding 50 Hz, unit 2.
  EXPECT_EQ(plan[0].channels, (std::vector<std::size_t>{2}));
  EXPECT_EQ(plan[1].channels, (std::vector<std::size_t>{0, 4}));
  EXPECT_EQ(plan[2].channels, (std::vector<std::size_t>{3}));
  EXPECT_EQ(plan[3].unit, 2);
}

TEST(ReadPlanner, BitsOfOneRegisterShareARead) {
  auto a = ch(1, Table::input, 7), b = ch(1, Table::input, 7);
  a.bit = 0;
  b.bit = 5;
  std::vector<ChannelSettings> c{a, b};
  const auto plan = plan_reads(c, all(c), {});
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_EQ(plan[0].count, 1);
}

TEST(ReadPlanner, OnlySelectedChannelsArePolled) {
  std::vector<ChannelSettings> c{ch(1, Table::holding, 0), ch(1, Table::holding, 50)};
  const auto plan = plan_reads(c, {1}, {});
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_EQ(plan[0].start, 50);
}

// A refused merged read is cut in halves by channel; each half spans only its own channels, so
// the gap between them (where a refused address may sit) is read by neither.
TEST(ReadPlanner, SplitCutsARefusedReadIntoHalvesSpanningOnlyTheirChannels) {
  std::vector<ChannelSettings> c{ch(1, Table::holding, 100), ch(1, Table::holding, 103, ValueType::u32),
                                 ch(1, Table::holding, 107), ch(1, Table::holding, 110, ValueType::f64)};
  const auto plan = plan_reads(c, all(c), {});
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_EQ(plan[0].start, 100);
  EXPECT_EQ(plan[0].count, 14);
  const auto [lo, hi] = split_read(plan[0], c);
  EXPECT_EQ(lo.start, 100);
  EXPECT_EQ(lo.count, 5);  // 100 and the u32 at 103..104
  EXPECT_EQ(lo.channels, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(hi.start, 107);
  EXPECT_EQ(hi.count, 7);  // 107 and the f64 at 110..113
  EXPECT_EQ(hi.channels, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(hi.unit, 1);
  EXPECT_EQ(hi.table, Table::holding);
  EXPECT_EQ(hi.poll_hz, plan[0].poll_hz);
  // Down to one channel each (what the bisection ends with).
  const auto [a, b] = split_read(hi, c);
  EXPECT_EQ(a.channels, (std::vector<std::size_t>{2}));
  EXPECT_EQ(a.count, 1);
  EXPECT_EQ(b.start, 110);
  EXPECT_EQ(b.count, 4);
}

TEST(ReadPlanner, SplitOfAnOddCountPutsTheExtraChannelInTheUpperHalf) {
  std::vector<ChannelSettings> c{ch(1, Table::coil, 0), ch(1, Table::coil, 1), ch(1, Table::coil, 5)};
  const auto plan = plan_reads(c, all(c), {});
  ASSERT_EQ(plan.size(), 1u);
  const auto [lo, hi] = split_read(plan[0], c);
  EXPECT_EQ(lo.channels.size(), 1u);
  EXPECT_EQ(hi.channels.size(), 2u);
  EXPECT_EQ(hi.start, 1);
  EXPECT_EQ(hi.count, 5);
}

}  // namespace
}  // namespace pb::modbus
