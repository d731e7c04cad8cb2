// Frame layouts: validation messages, multiplexed decoding, encoding that keeps other signals.
#include "drivers/can/frame_codec.hpp"

#include <gtest/gtest.h>

#include <array>
#include <map>

namespace pb::can {
namespace {

SignalSpec sig(std::string name, unsigned start, unsigned len, ByteOrder o = ByteOrder::intel) {
  SignalSpec s;
  s.name = std::move(name);
  s.field = {start, len, o};
  return s;
}

std::map<std::size_t, double> decode_all(const FrameCodec& c, std::span<const std::uint8_t> p) {
  std::map<std::size_t, double> out;
  c.decode(p, [&](std::size_t i, double v) { out[i] = v; });
  return out;
}

TEST(FrameLayout, DisjointSignalsAreValid) {
  FrameSpec f{{0x100, false}, 8, {sig("a", 0, 8), sig("b", 8, 8), sig("c", 23, 8, ByteOrder::motorola)}};
  EXPECT_TRUE(check_layout(f).empty());
}

TEST(FrameLayout, OverlapNamesBothSignalsAndTheBit) {
  FrameSpec f{{0x100, false}, 8, {sig("a", 0, 12), sig("b", 8, 8)}};
  auto p = check_layout(f);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].signal, 1u);
  EXPECT_EQ(p[0].message, "signal 'b' overlaps signal 'a' at bit 11; signals of one frame must use distinct bits");
}

TEST(FrameLayout, MotorolaOverlapAcrossTheSawtooth) {
  // Motorola start 0 length 4 uses bits 0, 15, 14, 13; an Intel byte 1 overlaps at 15.
  FrameSpec f{{0x100, false}, 8, {sig("m", 0, 4, ByteOrder::motorola), sig("i", 8, 8)}};
  auto p = check_layout(f);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].message.find("at bit 15"), std::string::npos) << p[0].message;
}

TEST(FrameLayout, PastTheFrameSaysTheValidBits) {
  FrameSpec f{{0x100, false}, 4, {sig("a", 28, 8)}};
  auto p = check_layout(f);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].message, "signal 'a' (start bit 28, length 8) runs past the frame's 4 bytes (bits 0..31)");
}

// Frame 0x200: a multiplexer in byte 0, then signal a on page 1 and b on page 2, in the same bits.
FrameSpec two_pages() {
  auto m = sig("mux", 0, 8);
  m.is_multiplexer = true;
  auto a = sig("a", 8, 16);
  a.mux_value = 1;
  auto b = sig("b", 8, 16);
  b.mux_value = 2;
  return FrameSpec{{0x200, false}, 8, {m, a, b}};
}

TEST(FrameLayout, SignalsOfDifferentPagesMayShareBits) {
  FrameSpec f = two_pages();
  EXPECT_TRUE(check_layout(f).empty());
  f.signals.push_back(sig("c", 16, 8));  // on every page: overlaps both
  EXPECT_EQ(check_layout(f).size(), 2u);
}

TEST(FrameLayout, PageWithoutMultiplexerIsAnError) {
  auto a = sig("a", 8, 16);
  a.mux_value = 1;
  FrameSpec f{{0x200, false}, 8, {a}};
  auto p = check_layout(f);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].message.find("no multiplexer"), std::string::npos);
}

TEST(FrameCodec, DecodesOnlyTheCurrentPage) {
  FrameSpec f = two_pages();
  f.signals[2].scaling.scale = 0.1;
  f.signals.push_back(sig("always", 56, 8));
  FrameCodec c(f);
  const std::array<std::uint8_t, 8> page1 = {0x01, 0x10, 0x27, 0, 0, 0, 0, 0x07};
  auto v = decode_all(c, page1);
  EXPECT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v.at(0), 1);
  EXPECT_DOUBLE_EQ(v.at(1), 10000);
  EXPECT_FALSE(v.contains(2));
  EXPECT_DOUBLE_EQ(v.at(3), 7);
  const std::array<std::uint8_t, 8> page2 = {0x02, 0x10, 0x27, 0, 0, 0, 0, 0x07};
  v = decode_all(c, page2);
  EXPECT_FALSE(v.contains(1));
  EXPECT_DOUBLE_EQ(v.at(2), 1000);
  const std::array<std::uint8_t, 8> page9 = {0x09, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(decode_all(c, page9).size(), 2u);  // the multiplexer and `always`
}

TEST(FrameCodec, SetKeepsTheOtherSignalsAsLastSet) {
  auto speed = sig("speed", 7, 16, ByteOrder::motorola);
  speed.scaling.scale = 0.01;
  auto flag = sig("flag", 16, 1);
  auto temp = sig("temp", 24, 8);
  temp.scaling = {true, 1, -40, {}, {}};
  FrameCodec c({{0x18FEF100, true}, 8, {speed, flag, temp}});
  EXPECT_TRUE(c.set(0, 123.45));  // 12345 = 0x3039, big-endian in bytes 0..1
  EXPECT_TRUE(c.set(2, -50));     // raw -10 = 0xF6
  EXPECT_TRUE(c.set(1, 1));
  const std::vector<std::uint8_t> expect = {0x30, 0x39, 0x01, 0xF6, 0, 0, 0, 0};
  EXPECT_EQ(std::vector<std::uint8_t>(c.bytes().begin(), c.bytes().end()), expect);
  EXPECT_FALSE(c.set(2, -50));  // unchanged bytes: nothing to send
  EXPECT_TRUE(c.set(1, 0));
  EXPECT_EQ(c.bytes()[0], 0x30);
  EXPECT_EQ(c.bytes()[2], 0x00);
  EXPECT_EQ(c.bytes()[3], 0xF6);
}

TEST(FrameCodec, SetOnAPageWritesItsMultiplexerValue) {
  auto m = sig("mux", 0, 4);
  m.is_multiplexer = true;
  auto a = sig("a", 8, 8);
  a.mux_value = 3;
  FrameCodec c({{0x300, false}, 2, {m, a}});
  c.set(1, 0x42);
  ASSERT_EQ(c.bytes().size(), 2u);
  EXPECT_EQ(c.bytes()[0], 0x03);
  EXPECT_EQ(c.bytes()[1], 0x42);
}

}  // namespace
}  // namespace pb::can
