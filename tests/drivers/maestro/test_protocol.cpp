// The serial command bytes (compact and Pololu protocol), range checks and error names, against
// the examples in the Maestro user's guide (pololu.com/docs/0J40/5.e) written out by hand.
#include "drivers/maestro/protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pb::maestro {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(MaestroProtocol, CompactSetTargetSplitsFourteenBitsIntoTwoSevenBitBytes) {
  Bytes b;
  ASSERT_TRUE(append_set_target(b, {}, 0, 6000));  // 1500 us
  EXPECT_EQ(b, (Bytes{0x84, 0x00, 0x70, 0x2E}));
  b.clear();
  ASSERT_TRUE(append_set_target(b, {}, 23, 16383));
  EXPECT_EQ(b, (Bytes{0x84, 23, 0x7F, 0x7F}));
}

TEST(MaestroProtocol, CompactSpeedAccelerationQueriesAndGoHome) {
  Bytes b;
  ASSERT_TRUE(append_set_speed(b, {}, 5, 140));
  ASSERT_TRUE(append_set_acceleration(b, {}, 5, 4));
  ASSERT_TRUE(append_get_position(b, {}, 2));
  append_get_errors(b, {});
  append_go_home(b, {});
  EXPECT_EQ(b, (Bytes{0x87, 5, 0x0C, 0x01, 0x89, 5, 0x04, 0x00, 0x90, 2, 0xA1, 0xA2}));
}

TEST(MaestroProtocol, PololuProtocolPrefixesDeviceNumberAndClearsBitSeven) {
  const Framing f{12};
  Bytes b;
  ASSERT_TRUE(append_set_target(b, f, 0, 6000));
  EXPECT_EQ(b, (Bytes{0xAA, 12, 0x04, 0x00, 0x70, 0x2E}));
  b.clear();
  ASSERT_TRUE(append_get_position(b, f, 1));
  append_get_errors(b, f);
  ASSERT_TRUE(append_set_speed(b, f, 1, 20));
  ASSERT_TRUE(append_set_acceleration(b, f, 1, 5));
  append_go_home(b, f);
  EXPECT_EQ(b, (Bytes{0xAA, 12, 0x10, 1, 0xAA, 12, 0x21, 0xAA, 12, 0x07, 1, 20, 0, 0xAA, 12, 0x09, 1, 5, 0, 0xAA, 12, 0x22}));
}

TEST(MaestroProtocol, OutOfRangeValuesAppendNothing) {
  Bytes b;
  EXPECT_FALSE(append_set_target(b, {}, 0, 16384));
  EXPECT_FALSE(append_set_target(b, {}, 24, 6000));
  EXPECT_FALSE(append_set_acceleration(b, {}, 0, 256));
  EXPECT_FALSE(append_get_position(b, {}, 24));
  EXPECT_TRUE(b.empty());
}

TEST(MaestroProtocol, MicrosecondsToQuarterMicrosecondTargets) {
  EXPECT_EQ(target_from_us(1500), 6000);
  EXPECT_EQ(target_from_us(0), 0);
  EXPECT_EQ(target_from_us(1000.1), 4000);      // rounded to the nearest quarter
  EXPECT_EQ(target_from_us(4095.75), 16383);
  EXPECT_FALSE(target_from_us(4096));
  EXPECT_FALSE(target_from_us(-1));
  EXPECT_FALSE(target_from_us(std::nan("")));
}

TEST(MaestroProtocol, RepliesAreLowByteFirst) {
  const std::uint8_t r[2] = {0x70, 0x17};
  EXPECT_EQ(reply_value(std::span<const std::uint8_t, 2>(r, 2)), 0x1770);  // 6000
}

TEST(MaestroProtocol, ErrorBitsHaveTheNamesOfProtocolH) {
  EXPECT_EQ(describe_errors(0), "none");
  EXPECT_EQ(describe_errors(1u << 5), "serial_timeout");
  EXPECT_EQ(describe_errors(0x0001 | 0x0010 | 0x0100), "serial_signal, serial_protocol, script_program_counter");
  EXPECT_EQ(error_names(0x1004), (std::vector<std::string>{"serial_buffer_full", "bit 12"}));
}

TEST(MaestroProtocol, SetMultipleTargetsIsCountFirstChannelThenTwoBytesEach) {
  std::vector<std::uint8_t> out;
  const std::vector<std::uint16_t> t = {6000, 4000};
  ASSERT_TRUE(append_set_multiple_targets(out, {}, 3, t));
  EXPECT_EQ(out, (std::vector<std::uint8_t>{0x9F, 2, 3, 0x70, 0x2E, 0x20, 0x1F}));
  out.clear();
  ASSERT_TRUE(append_set_multiple_targets(out, {12}, 0, std::vector<std::uint16_t>{1}));
  EXPECT_EQ(out, (std::vector<std::uint8_t>{0xAA, 12, 0x1F, 1, 0, 1, 0}));
  out.clear();
  EXPECT_FALSE(append_set_multiple_targets(out, {}, 23, t));  // channel 24 does not exist
  EXPECT_FALSE(append_set_multiple_targets(out, {}, 0, std::vector<std::uint16_t>{}));
  EXPECT_FALSE(append_set_multiple_targets(out, {}, 0, std::vector<std::uint16_t>{16384}));
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace pb::maestro
