// Due writes merge into one request when exactly adjacent, or when the gap between them is
// made of outputs whose value is on the device already (fillers), within the limits.
#include <gtest/gtest.h>

#include "drivers/modbus/write_batcher.hpp"

namespace pb::modbus {
namespace {

ChannelSettings out(int unit, Table t, int address, ValueType type = ValueType::u16) {
  ChannelSettings c;
  c.unit = unit;
  c.table = t;
  c.address = address;
  c.type = type;
  c.direction = drivers::Direction::output;
  return c;
}

WriteItem item(std::size_t i, const ChannelSettings& c, std::vector<std::uint16_t> w) {
  WriteItem it{i, &c, {}};
  it.value.count = std::uint8_t(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) it.value.words[k] = w[k];
  return it;
}

TEST(WriteBatcher, AdjacentRegistersBecomeOneWriteInAddressOrder) {
  auto a = out(1, Table::holding, 11, ValueType::u32), b = out(1, Table::holding, 10);
  const auto batches = batch_writes({item(0, a, {2, 3}), item(1, b, {1})});
  ASSERT_EQ(batches.size(), 1u);
  EXPECT_EQ(batches[0].address, 10);
  EXPECT_EQ(batches[0].words, (std::vector<std::uint16_t>{1, 2, 3}));
  EXPECT_EQ(batches[0].items.size(), 2u);
}

TEST(WriteBatcher, AGapIsNeverWrittenThrough) {
  auto a = out(1, Table::holding, 10), b = out(1, Table::holding, 12);
  EXPECT_EQ(batch_writes({item(0, a, {1}), item(1, b, {2})}).size(), 2u);
}

TEST(WriteBatcher, UnitsAndTablesStaySeparate) {
  auto a = out(1, Table::holding, 10), b = out(2, Table::holding, 11), c = out(1, Table::coil, 11);
  EXPECT_EQ(batch_writes({item(0, a, {1}), item(1, b, {2}), item(2, c, {1})}).size(), 3u);
}

TEST(WriteBatcher, BitOfARegisterIsItsOwnMaskedWrite) {
  auto a = out(1, Table::holding, 10), b = out(1, Table::holding, 11);
  b.bit = 4;
  const auto batches = batch_writes({item(0, a, {1}), item(1, b, {1})});
  ASSERT_EQ(batches.size(), 2u);
  EXPECT_EQ(batches[1].bit, 4);
}

TEST(WriteBatcher, RespectsTheRegisterLimit) {
  std::vector<ChannelSettings> chans;
  for (int i = 0; i < 130; ++i) chans.push_back(out(1, Table::holding, i));
  std::vector<WriteItem> items;
  for (std::size_t i = 0; i < chans.size(); ++i) items.push_back(item(i, chans[i], {std::uint16_t(i)}));
  const auto batches = batch_writes(items);
  ASSERT_EQ(batches.size(), 2u);
  EXPECT_EQ(batches[0].words.size(), 123u);
}

TEST(WriteBatcher, AdjacentCoilsMerge) {
  auto a = out(1, Table::coil, 0, ValueType::boolean), b = out(1, Table::coil, 1, ValueType::boolean);
  const auto batches = batch_writes({item(0, a, {1}), item(1, b, {0})});
  ASSERT_EQ(batches.size(), 1u);
  EXPECT_EQ(batches[0].words, (std::vector<std::uint16_t>{1, 0}));
}

// One change set of outputs at 10 and 12 with an output at 11 that did not change: one request
// that writes 11 again with the value it has, not two.
TEST(WriteBatcher, AGapOfOutputsWithKnownValuesIsWrittenThrough) {
  auto a = out(1, Table::holding, 10), b = out(1, Table::holding, 11), c = out(1, Table::holding, 12);
  const auto batches = batch_writes({item(0, a, {1}), item(2, c, {3})}, {item(1, b, {2})});
  ASSERT_EQ(batches.size(), 1u);
  EXPECT_EQ(batches[0].address, 10);
  EXPECT_EQ(batches[0].words, (std::vector<std::uint16_t>{1, 2, 3}));
  ASSERT_EQ(batches[0].items.size(), 3u);
  EXPECT_TRUE(batches[0].items[1].filler);
}

TEST(WriteBatcher, FillersNeverStartOrEndABatchNorMakeOneAlone) {
  auto f0 = out(1, Table::holding, 9), a = out(1, Table::holding, 10), f1 = out(1, Table::holding, 11);
  auto lone = out(1, Table::holding, 20);
  const auto batches = batch_writes({item(1, a, {5})}, {item(0, f0, {4}), item(2, f1, {6}), item(3, lone, {7})});
  ASSERT_EQ(batches.size(), 1u);
  EXPECT_EQ(batches[0].address, 10);
  EXPECT_EQ(batches[0].words, (std::vector<std::uint16_t>{5}));
}

TEST(WriteBatcher, AGapWithARegisterNoOutputOwnsStaysTwoWrites) {
  // 11 is an output with a known value, 12 belongs to nobody: 10..11 and 13 stay apart.
  auto a = out(1, Table::holding, 10), f = out(1, Table::holding, 11), c = out(1, Table::holding, 13);
  const auto batches = batch_writes({item(0, a, {1}), item(2, c, {3})}, {item(1, f, {2})});
  ASSERT_EQ(batches.size(), 2u);
  EXPECT_EQ(batches[0].words, (std::vector<std::uint16_t>{1}));
  EXPECT_EQ(batches[1].address, 13);
}

TEST(WriteBatcher, FillersCountTowardsTheLimitAndABatchCutThereEndsOnADueOutput) {
  std::vector<ChannelSettings> chans;
  for (int i = 0; i < 10; ++i) chans.push_back(out(1, Table::holding, i));
  std::vector<WriteItem> due, fillers;
  for (std::size_t i = 0; i < chans.size(); ++i)
    (i % 3 == 0 ? due : fillers).push_back(item(i, chans[i], {std::uint16_t(i)}));
  const auto batches = batch_writes(due, fillers, 5);  // due: 0, 3, 6, 9
  ASSERT_EQ(batches.size(), 2u);
  EXPECT_EQ(batches[0].address, 0);
  EXPECT_EQ(batches[0].words.size(), 4u);  // 0..3 (4 would make 5 but end on a filler)
  EXPECT_EQ(batches[1].address, 6);
  EXPECT_EQ(batches[1].words.size(), 4u);  // 6..9
}

TEST(WriteBatcher, BitOutputsAreNeverFillers) {
  auto a = out(1, Table::holding, 10), f = out(1, Table::holding, 11), c = out(1, Table::holding, 12);
  f.bit = 3;
  const auto batches = batch_writes({item(0, a, {1}), item(2, c, {3})}, {item(1, f, {1})});
  EXPECT_EQ(batches.size(), 2u);
}

}  // namespace
}  // namespace pb::modbus
