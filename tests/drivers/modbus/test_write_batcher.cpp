// Due writes merge into one request only when exactly adjacent and within the limits.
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

}  // namespace
}  // namespace pb::modbus
