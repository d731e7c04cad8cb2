// Signal bit fields and scaling, against payloads written out by hand in DBC conventions.
#include "drivers/can/signal_codec.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>

namespace pb::can {
namespace {

using Bytes = std::array<std::uint8_t, 8>;

// A payload, a field of it, and the raw value the field holds.
struct Extract {
  std::string name;
  Bytes payload;
  BitField field;
  std::uint64_t raw = 0;
};

const Extract kExtracts[] = {
    {"IntelByteAligned16Bit", {0x00, 0x34, 0x12, 0, 0, 0, 0, 0}, {8, 16, ByteOrder::intel}, 0x1234u},
    // 0x2AB over bits 3..12: low five bits 01011 in byte 0 bits 3..7, high five 10101 in byte 1.
    {"IntelOddPositionSpansTwoBytes", {0x58, 0x15, 0, 0, 0, 0, 0, 0}, {3, 10, ByteOrder::intel}, 0x2ABu},
    // Start bit 7 is the MSB of byte 0: the bytes read as a big-endian word.
    {"MotorolaByteAligned16Bit", {0x12, 0x34, 0, 0, 0, 0, 0, 0}, {7, 16, ByteOrder::motorola}, 0x1234u},
    // 0xABC, MSB at bit 4: 10101 in byte 0 bits 4..0, then 0111100 in byte 1 bits 7..1.
    {"MotorolaOddPositionFollowsTheSawtooth", {0x15, 0x78, 0, 0, 0, 0, 0, 0}, {4, 12, ByteOrder::motorola}, 0xABCu},
};

class SignalCodecExtract : public ::testing::TestWithParam<Extract> {};

TEST_P(SignalCodecExtract, ReadsTheField) {
  const auto& e = GetParam();
  EXPECT_EQ(extract_raw(e.payload, e.field), e.raw);
}

INSTANTIATE_TEST_SUITE_P(SignalCodec, SignalCodecExtract, ::testing::ValuesIn(kExtracts),
                         [](const auto& info) { return info.param.name; });

TEST(SignalCodec, InsertWritesOnlyTheFieldsBits) {
  Bytes p;
  p.fill(0xFF);
  insert_raw(p, {3, 10, ByteOrder::intel}, 0);
  EXPECT_EQ(p[0], 0x07);
  EXPECT_EQ(p[1], 0xE0);
  EXPECT_EQ(p[2], 0xFF);
  p.fill(0x00);
  insert_raw(p, {4, 12, ByteOrder::motorola}, 0xABC);
  EXPECT_EQ(p[0], 0x15);
  EXPECT_EQ(p[1], 0x78);
}

TEST(SignalCodec, InsertThenExtractRoundTripsBothOrders) {
  for (auto order : {ByteOrder::intel, ByteOrder::motorola}) {
    Bytes p{};
    const BitField f{order == ByteOrder::intel ? 13u : 21u, 19, order};
    ASSERT_TRUE(fits(f, 8));
    insert_raw(p, f, 0x5A5A5);
    EXPECT_EQ(extract_raw(p, f), 0x5A5A5u);
  }
}

TEST(SignalCodec, Full64BitIntel) {
  const Bytes p = {0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01};
  EXPECT_EQ(extract_raw(p, {0, 64, ByteOrder::intel}), 0x0102030405060708u);
  EXPECT_EQ(extract_raw(p, {7, 64, ByteOrder::motorola}), 0x0807060504030201u);
}

TEST(SignalCodec, FitsChecksTheLastBit) {
  EXPECT_TRUE(fits({59, 5, ByteOrder::intel}, 8));
  EXPECT_FALSE(fits({60, 5, ByteOrder::intel}, 8));
  EXPECT_TRUE(fits({7, 64, ByteOrder::motorola}, 8));
  EXPECT_FALSE(fits({0, 2, ByteOrder::motorola}, 1));  // bit 0 then bit 15: a second byte
  EXPECT_TRUE(fits({63, 2, ByteOrder::motorola}, 8));  // bits 63, 62
  EXPECT_FALSE(fits({57, 3, ByteOrder::motorola}, 8));  // 57, 56, then 71
  EXPECT_FALSE(fits({0, 0, ByteOrder::intel}, 8));
  EXPECT_FALSE(fits({0, 65, ByteOrder::intel}, 16));
}

TEST(SignalCodec, SignedAndScaled) {
  const Scaling s{true, 0.5, 10, {}, {}};
  EXPECT_DOUBLE_EQ(to_physical(0xFE, 8, s), 9.0);  // -2 * 0.5 + 10
  EXPECT_DOUBLE_EQ(to_physical(0x7F, 8, s), 73.5);
  EXPECT_DOUBLE_EQ(to_physical(0x800, 12, {true, 1, 0, {}, {}}), -2048.0);
  EXPECT_DOUBLE_EQ(to_physical(0x800, 12, {false, 1, 0, {}, {}}), 2048.0);
}

TEST(SignalCodec, SignedMotorolaFromPayload) {
  // -300 in 12 bits is 0xED4: MSB at bit 4 -> byte 0 = 11101, byte 1 = 1010100 << 1.
  const Bytes p = {0x1D, 0xA8, 0, 0, 0, 0, 0, 0};
  const BitField f{4, 12, ByteOrder::motorola};
  EXPECT_DOUBLE_EQ(to_physical(extract_raw(p, f), 12, {true, 1, 0, {}, {}}), -300.0);
}

TEST(SignalCodec, ToRawRoundsClampsAndSaturates) {
  EXPECT_EQ(to_raw(12.34, 16, {false, 0.1, 0, {}, {}}), 123u);
  EXPECT_EQ(to_raw(9.0, 8, {true, 0.5, 10, {}, {}}), 0xFEu);
  EXPECT_EQ(to_raw(50, 8, {false, 1, 0, 0.0, 40.0}), 40u);   // physical max
  EXPECT_EQ(to_raw(300, 8, {false, 1, 0, {}, {}}), 255u);    // bit range
  EXPECT_EQ(to_raw(-5, 8, {false, 1, 0, {}, {}}), 0u);
  EXPECT_EQ(to_raw(-200, 8, {true, 1, 0, {}, {}}), 0x80u);   // -128
  EXPECT_EQ(to_raw(1e30, 64, {false, 1, 0, {}, {}}), 18446744073709549568u);
}

}  // namespace
}  // namespace pb::can
