// What the driver sends for the values written to a board's outputs: conversions, coalescing,
// the 7-segment and LCD images, rewriting everything after a reconnect.
#include "drivers/mobiflight/output_commands.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/settings_parse.hpp"

namespace pb::mobiflight {
namespace {

struct Board {
  OutputCommands out;
  BoardConfig config;
  std::optional<std::vector<BoardEntry>> entries;

  explicit Board(const std::string& text) {
    std::string why;
    config = *parse_board_config(text, &why);
  }
  drivers::ChannelId bind(std::string_view ch, Binding as = Binding::output) {
    std::string why;
    auto spec = parse_channel(ch, as, &why);
    EXPECT_TRUE(spec) << why;
    return std::get<drivers::ChannelId>(out.bind(*spec));
  }
  std::string take() {
    std::string s;
    out.take_commands(s);
    return s;
  }
};

const char* kConfig = "3.13.Led1:6.9.Servo1:6.8.Servo2:15.30.31.32.33.34.0.0.0.0.St1:16.0.40.42.41.10.2.Com1:7.39.16.2.Lcd1:10.5.6.7.2.Sr1:";

TEST(OutputCommands, ConversionsPerKind) {
  Board b(kConfig);
  const auto led = b.bind("output.Led1");
  const auto servo = b.bind("servo.Servo2");
  const auto st = b.bind("stepper.St1");
  const auto sr = b.bind("outputshifter.Sr1.9");
  EXPECT_EQ(b.out.place_all(b.config, b.entries), "");
  EXPECT_TRUE(b.out.set(led, 0.5));
  EXPECT_TRUE(b.out.set(servo, 90.4));
  EXPECT_TRUE(b.out.set(st, -1234.6));
  EXPECT_TRUE(b.out.set(sr, 1));
  EXPECT_EQ(b.take(), "2,0,128;4,1,90;3,0,-1235;27,0,9,1;");
  EXPECT_TRUE(b.out.set(led, 7));      // clamped
  EXPECT_TRUE(b.out.set(servo, -30));  // clamped
  EXPECT_EQ(b.take(), "2,0,255;4,1,0;");
  EXPECT_FALSE(b.out.set(led, std::nan("")));
  EXPECT_EQ(b.take(), "");
}

TEST(OutputCommands, LatestValueWinsAndTheSameValueSendsNothing) {
  Board b(kConfig);
  const auto led = b.bind("output.Led1");
  b.out.place_all(b.config, b.entries);
  b.out.set(led, 0);
  b.out.set(led, 1);
  b.out.set(led, 0.2);
  EXPECT_EQ(b.take(), "2,0,51;");
  b.out.set(led, 0.2);
  EXPECT_EQ(b.take(), "");
}

TEST(OutputCommands, StepperResetAndZeroOnARise) {
  Board b(kConfig);
  const auto reset = b.bind("stepper.St1.reset");
  const auto zero = b.bind("stepper.St1.zero");
  b.out.place_all(b.config, b.entries);
  b.out.set(reset, 1);
  b.out.set(reset, 1);
  b.out.set(zero, 0);
  EXPECT_EQ(b.take(), "21,0;");
  b.out.set(reset, 0);
  b.out.set(zero, 1);
  EXPECT_EQ(b.take(), "22,0;");
  b.out.mark_all_dirty(b.entries);
  EXPECT_EQ(b.take(), "");  // commands, not states: a reconnect does not repeat them
}

TEST(OutputCommands, SegmentsShowNumbersAndTextsThroughTheRules) {
  Board b(kConfig);
  const auto num = b.bind("segment.Com1");
  const auto text = b.bind("segment.Com1.1", Binding::text);
  const auto bright = b.bind("segment.Com1.brightness");
  b.out.place_all(b.config, b.entries);
  b.out.set(num, 118.25);
  EXPECT_TRUE(b.out.set_text(text, "---.---"));
  b.out.set(bright, 0.5);
  // 118.25 right-aligned on 8 digits: the point on digit 2 (bit 2); mask 0xFF.
  EXPECT_EQ(b.take(), "1,0,0,   11825,4,255;1,0,1,  ------,8,255;26,0,0,8;26,0,1,8;");
  b.out.set(num, 123456789);  // too long: dashes, never a cut number
  EXPECT_EQ(b.take(), "1,0,0,--------,0,255;");
  EXPECT_FALSE(b.out.set_text(num, "x"));  // a numeric binding takes numbers
}

TEST(OutputCommands, ASegmentWindowOfFewerDigits) {
  Board b(kConfig);
  auto p = test::parse_settings(
      "driver: mobiflight\nport: /dev/x\nboard:\n  - { segment: Com1, pins: { data: 40, clk: 41, cs: 42 }, digits: 5, modules: 2 }\n",
      "devices.mega", parse_mobiflight_settings);
  b.entries = *p.settings->board;
  const auto text = b.bind("segment.Com1", Binding::text);
  b.out.place_all(b.config, b.entries);
  b.out.set_text(text, "12.5");
  EXPECT_EQ(b.take(), "1,0,0,  125,2,31;");  // digits 4..0, the point on digit 1
}

TEST(OutputCommands, LcdLinesMakeOneScreen) {
  Board b(kConfig);
  const auto line2 = b.bind("lcd.Lcd1.2", Binding::text);
  const auto whole = b.bind("lcd.Lcd1", Binding::text);
  b.out.place_all(b.config, b.entries);
  b.out.set_text(line2, "NAV1 113.90");
  EXPECT_EQ(b.take(), "25,0,                NAV1 113.90     ;");
  b.out.set_text(whole, "COM1 118.250\nCOM2 121,5; x/y");
  EXPECT_EQ(b.take(), "25,0,COM1 118.250    COM2 121/,5/; x//y ;");
  b.out.set_text(whole, "COM1 118.250\nCOM2 121,5; x/y");
  EXPECT_EQ(b.take(), "");
}

TEST(OutputCommands, EscapesThatWouldOverflowTheFirmwaresBufferBecomeSpaces) {
  Board b("7.39.20.4.Lcd1:");
  const auto whole = b.bind("lcd.Lcd1", Binding::text);
  b.out.place_all(b.config, b.entries);
  b.out.set_text(whole, std::string(80, ','));
  std::string s = b.take();
  EXPECT_LE(s.size() - 1, 94u);  // without its ';'
  EXPECT_EQ(s.substr(0, 5), "25,0,");
}

TEST(OutputCommands, EverythingIsWrittenAgainAfterAReconnectAndSpeedsFirst) {
  Board b(kConfig);
  auto p = test::parse_settings(
      "driver: mobiflight\nport: /dev/x\nboard:\n  - { stepper: St1, pins: [30, 31, 32, 33], home: 34, speed: 600 }\n",
      "devices.mega", parse_mobiflight_settings);
  b.entries = *p.settings->board;
  const auto led = b.bind("output.Led1");
  const auto st = b.bind("stepper.St1");
  const auto lcd = b.bind("lcd.Lcd1.1", Binding::text);
  b.out.set(led, 1);  // before the board is there: kept
  b.out.set(st, 200);
  b.out.set_text(lcd, "HI");
  EXPECT_EQ(b.out.place_all(b.config, b.entries), "");
  b.out.mark_all_dirty(b.entries);
  EXPECT_EQ(b.take(), "31,0,600,800;2,0,255;3,0,200;25,0,HI                              ;");
  EXPECT_EQ(b.take(), "");
  b.out.place_all(b.config, b.entries);
  b.out.mark_all_dirty(b.entries);
  EXPECT_EQ(b.take(), "31,0,600,800;2,0,255;3,0,200;25,0,HI                              ;");
}

TEST(OutputCommands, ChannelsTheBoardDoesNotHaveAreNamedAndNotWritten) {
  Board b(kConfig);
  const auto ghost = b.bind("servo.Ghost");
  EXPECT_NE(b.out.place_all(b.config, b.entries).find("the board has no servo named 'Ghost'"), std::string::npos);
  b.out.set(ghost, 10);
  EXPECT_EQ(b.take(), "");
}

}  // namespace
}  // namespace pb::mobiflight
