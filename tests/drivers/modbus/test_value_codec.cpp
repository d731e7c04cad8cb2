// Registers <-> values for every type and word order, against words written by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drivers/modbus/value_codec.hpp"

namespace pb::modbus {
namespace {

using W = std::vector<std::uint16_t>;

RawValue raw(W w) {
  RawValue r;
  r.count = std::uint8_t(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) r.words[i] = w[i];
  return r;
}

struct Case {
  ValueType type;
  WordOrder order;
  W words;
  double value;
};

class WordOrders : public ::testing::TestWithParam<Case> {};

TEST_P(WordOrders, DecodesHandWrittenWordsAndEncodesThemBack) {
  const auto& c = GetParam();
  EXPECT_EQ(decode_raw(c.words, c.type, c.order), c.value);
  EXPECT_EQ(encode_raw(c.value, c.type, c.order), raw(c.words));
}

INSTANTIATE_TEST_SUITE_P(
    AllTypes, WordOrders,
    ::testing::Values(
        Case{ValueType::u16, WordOrder::ABCD, {0x1234}, 0x1234}, Case{ValueType::u16, WordOrder::CDAB, {0x1234}, 0x1234},
        Case{ValueType::u16, WordOrder::BADC, {0x3412}, 0x1234}, Case{ValueType::u16, WordOrder::DCBA, {0x3412}, 0x1234},
        Case{ValueType::s16, WordOrder::ABCD, {0xfffe}, -2}, Case{ValueType::s16, WordOrder::BADC, {0xfeff}, -2},
        Case{ValueType::u32, WordOrder::ABCD, {0x1234, 0x5678}, 0x12345678},
        Case{ValueType::u32, WordOrder::CDAB, {0x5678, 0x1234}, 0x12345678},
        Case{ValueType::u32, WordOrder::BADC, {0x3412, 0x7856}, 0x12345678},
        Case{ValueType::u32, WordOrder::DCBA, {0x7856, 0x3412}, 0x12345678},
        Case{ValueType::s32, WordOrder::ABCD, {0xffff, 0xfffe}, -2}, Case{ValueType::s32, WordOrder::CDAB, {0xfffe, 0xffff}, -2},
        Case{ValueType::s32, WordOrder::DCBA, {0xfeff, 0xffff}, -2},
        Case{ValueType::f32, WordOrder::ABCD, {0x3fc0, 0x0000}, 1.5}, Case{ValueType::f32, WordOrder::CDAB, {0x0000, 0x3fc0}, 1.5},
        Case{ValueType::f32, WordOrder::BADC, {0xc03f, 0x0000}, 1.5}, Case{ValueType::f32, WordOrder::DCBA, {0x0000, 0xc03f}, 1.5},
        Case{ValueType::u64, WordOrder::ABCD, {0x0001, 0x0203, 0x0405, 0x0607}, double(0x0001020304050607ull)},
        Case{ValueType::u64, WordOrder::CDAB, {0x0607, 0x0405, 0x0203, 0x0001}, double(0x0001020304050607ull)},
        Case{ValueType::u64, WordOrder::BADC, {0x0100, 0x0302, 0x0504, 0x0706}, double(0x0001020304050607ull)},
        Case{ValueType::u64, WordOrder::DCBA, {0x0706, 0x0504, 0x0302, 0x0100}, double(0x0001020304050607ull)},
        Case{ValueType::s64, WordOrder::ABCD, {0xffff, 0xffff, 0xffff, 0xfffe}, -2},
        Case{ValueType::s64, WordOrder::CDAB, {0xfffe, 0xffff, 0xffff, 0xffff}, -2},
        Case{ValueType::f64, WordOrder::ABCD, {0x3ff0, 0, 0, 0}, 1.0}, Case{ValueType::f64, WordOrder::CDAB, {0, 0, 0, 0x3ff0}, 1.0},
        Case{ValueType::f64, WordOrder::BADC, {0xf03f, 0, 0, 0}, 1.0}, Case{ValueType::f64, WordOrder::DCBA, {0, 0, 0, 0xf03f}, 1.0},
        Case{ValueType::f64, WordOrder::ABCD, {0xc009, 0x21fb, 0x5444, 0x2d18}, -3.141592653589793}));

ChannelSettings channel(ValueType t, double scale = 1, double offset = 0) {
  ChannelSettings c;
  c.table = Table::holding;
  c.type = t;
  c.scale = scale;
  c.offset = offset;
  return c;
}

TEST(ValueCodec, ScaleAndOffsetApplyBothWays) {
  const auto c = channel(ValueType::u16, 0.1, -10);
  EXPECT_NEAR(decode(c, W{1234}), 113.4, 1e-9);
  EXPECT_EQ(encode(c, 113.4), raw({1234}));
}

TEST(ValueCodec, IntegersRoundToNearest) {
  EXPECT_EQ(encode(channel(ValueType::u16), 2.6), raw({3}));
  EXPECT_EQ(encode(channel(ValueType::s16), -2.6), raw({0xfffd}));
}

TEST(ValueCodec, OutOfRangeSaturatesInsteadOfWrapping) {
  EXPECT_EQ(encode(channel(ValueType::u16), 70000), raw({0xffff}));
  EXPECT_EQ(encode(channel(ValueType::u16), -5), raw({0}));
  EXPECT_EQ(encode(channel(ValueType::s16), -40000), raw({0x8000}));
  EXPECT_EQ(encode(channel(ValueType::u32), 1e12), raw({0xffff, 0xffff}));
  EXPECT_EQ(encode(channel(ValueType::s64), 1e30), raw({0x7fff, 0xffff, 0xffff, 0xffff}));
  EXPECT_EQ(encode(channel(ValueType::u64), -1), raw({0, 0, 0, 0}));
}

TEST(ValueCodec, NanIsNotWritable) { EXPECT_FALSE(encode(channel(ValueType::f32), std::nan("")).has_value()); }

TEST(ValueCodec, BitOfRegisterReadsOneFlagUnscaled) {
  auto c = channel(ValueType::boolean, 10, 5);
  c.bit = 3;
  EXPECT_EQ(decode(c, W{0x0008}), 1.0);
  EXPECT_EQ(decode(c, W{0xfff7}), 0.0);
  EXPECT_EQ(encode(c, 1.0), raw({1}));
}

TEST(ValueCodec, CoilIsZeroOrOne) {
  ChannelSettings c;
  c.table = Table::coil;
  c.type = ValueType::boolean;
  EXPECT_EQ(decode(c, W{1}), 1.0);
  EXPECT_EQ(encode(c, 0.2), raw({1}));
  EXPECT_EQ(encode(c, 0.0), raw({0}));
}

}  // namespace
}  // namespace pb::modbus
