// The board's channel names: parsed, checked against board: entries, placed on a live config,
// offered for `devices`, and the config turned back into board: entries to paste.
#include "drivers/mobiflight/board_channels.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::mobiflight {
namespace {

ChannelSpec spec(std::string_view ch, Binding as) {
  std::string why;
  auto c = parse_channel(ch, as, &why);
  EXPECT_TRUE(c) << ch << ": " << why;
  return c.value_or(ChannelSpec{});
}

std::string refused(std::string_view ch, Binding as) {
  std::string why;
  EXPECT_FALSE(parse_channel(ch, as, &why)) << ch;
  return why;
}

TEST(BoardChannels, NamesRoundTrip) {
  for (auto [ch, as] : std::vector<std::pair<std::string, Binding>>{
           {"button.Btn1", Binding::input}, {"encoder.Enc1", Binding::input}, {"encoder.Enc1.up", Binding::input},
           {"encoder.Enc1.down", Binding::input}, {"analog.Pot1", Binding::input}, {"inputshifter.Sh1.7", Binding::input},
           {"diginmux.Mux1.15", Binding::input}, {"output.Led1", Binding::output}, {"servo.S1", Binding::output},
           {"stepper.St1", Binding::output}, {"stepper.St1.reset", Binding::output}, {"stepper.St1.zero", Binding::output},
           {"segment.Com1.1", Binding::output}, {"segment.Com1.brightness", Binding::output},
           {"outputshifter.Sr1.3", Binding::output}, {"lcd.Lcd1.2", Binding::text}, {"segment.Com1.1", Binding::text}})
    EXPECT_EQ(spec(ch, as).channel(), ch);
  EXPECT_EQ(spec("segment.Com1", Binding::text).channel(), "segment.Com1.0");
  EXPECT_EQ(spec("lcd.Lcd1", Binding::text).role, Role::text);
  EXPECT_EQ(spec("lcd.Lcd1.1", Binding::text).sub, 0);  // lines from 1 in the panel, from 0 inside
}

TEST(BoardChannels, WhatIsNotAChannelSaysWhatIs) {
  EXPECT_NE(refused("servo.S1", Binding::input).find("is not an input; inputs: button.NAME"), std::string::npos);
  EXPECT_NE(refused("button.B1", Binding::output).find("is not an output; outputs:"), std::string::npos);
  EXPECT_NE(refused("lcd.L1", Binding::output).find("takes text: give the output a format:"), std::string::npos);
  EXPECT_NE(refused("servo.S1", Binding::text).find("does not show text"), std::string::npos);
  EXPECT_NE(refused("lcd.L1.0", Binding::text).find("LCD lines are numbered from 1"), std::string::npos);
  EXPECT_NE(refused("knob.K1", Binding::input).find("unknown kind 'knob'"), std::string::npos);
  EXPECT_NE(refused("button", Binding::input).find("expected KIND.NAME"), std::string::npos);
  EXPECT_NE(refused("inputshifter.Sh1", Binding::input).find("needs the pin"), std::string::npos);
  EXPECT_NE(refused("button.B1.x.y", Binding::input).find("expected KIND.NAME or KIND.NAME.PART"), std::string::npos);
}

std::vector<BoardEntry> entries(const std::string& board_yaml) {
  auto p = test::parse_settings("driver: mobiflight\nport: /dev/ttyACM0\nboard:\n" + board_yaml, "devices.mega",
                                parse_mobiflight_settings);
  EXPECT_TRUE(p.settings) << p.messages;
  return p.settings ? *p.settings->board : std::vector<BoardEntry>{};
}

TEST(BoardChannels, CheckedAgainstTheBoardEntries) {
  const auto e = entries(
      "  - { button: Btn1, pin: 22 }\n  - { button: Btn2, pin: 23 }\n"
      "  - { segment: Com1, pins: { data: 40, clk: 41, cs: 42 }, modules: 2 }\n"
      "  - { lcd: Lcd1, address: 0x27, columns: 16, lines: 2 }\n"
      "  - { inputshifter: Sh1, pins: { latch: 1, clock: 2, data: 3 } }\n");
  std::string why;
  EXPECT_TRUE(check_channel(spec("button.Btn2", Binding::input), e, &why)) << why;
  EXPECT_FALSE(check_channel(spec("button.Btn3", Binding::input), e, &why));
  EXPECT_EQ(why, "board: has no button named 'Btn3' (its buttons: Btn1, Btn2)");
  EXPECT_FALSE(check_channel(spec("servo.S1", Binding::output), e, &why));
  EXPECT_EQ(why, "board: has no servo named 'S1' (it has no servo at all)");
  EXPECT_TRUE(check_channel(spec("segment.Com1.1", Binding::text), e, &why));
  EXPECT_FALSE(check_channel(spec("segment.Com1.2", Binding::text), e, &why));
  EXPECT_EQ(why, "segment Com1 has 2 modules (numbered from 0)");
  EXPECT_FALSE(check_channel(spec("lcd.Lcd1.3", Binding::text), e, &why));
  EXPECT_EQ(why, "lcd Lcd1 has 2 lines (numbered from 1)");
  EXPECT_TRUE(check_channel(spec("inputshifter.Sh1.7", Binding::input), e, &why));
  EXPECT_FALSE(check_channel(spec("inputshifter.Sh1.8", Binding::input), e, &why));
}

TEST(BoardChannels, PlacedOnTheLiveConfig) {
  std::string why;
  auto c = parse_board_config("3.13.Led1:3.12.Led2:16.253.2.0.3.7.1.Xpdr:16.0.40.42.41.10.2.Com1:7.39.20.4.Lcd1:10.5.6.7.2.Sr1:", &why);
  ASSERT_TRUE(c) << why;
  auto led = place(spec("output.Led2", Binding::output), *c, std::nullopt, &why);
  ASSERT_TRUE(led) << why;
  EXPECT_EQ(led->index, 1);
  auto xpdr = place(spec("segment.Xpdr", Binding::text), *c, std::nullopt, &why);
  ASSERT_TRUE(xpdr);
  EXPECT_EQ(xpdr->digits, 4);  // a TM1637 with 4 digits
  auto com = place(spec("segment.Com1.1", Binding::text), *c, std::nullopt, &why);
  ASSERT_TRUE(com);
  EXPECT_EQ(com->index, 1);
  EXPECT_EQ(com->digits, 8);
  EXPECT_EQ(com->modules, 2);
  auto lcd = place(spec("lcd.Lcd1.4", Binding::text), *c, std::nullopt, &why);
  ASSERT_TRUE(lcd);
  EXPECT_EQ(lcd->columns, 20);
  EXPECT_EQ(lcd->lines, 4);
  EXPECT_TRUE(place(spec("outputshifter.Sr1.15", Binding::output), *c, std::nullopt, &why));
  EXPECT_FALSE(place(spec("outputshifter.Sr1.16", Binding::output), *c, std::nullopt, &why));
  EXPECT_FALSE(place(spec("servo.S1", Binding::output), *c, std::nullopt, &why));
  EXPECT_NE(why.find("the board has no servo named 'S1' (it has: output Led1, output Led2"), std::string::npos) << why;
  // The entry's digits: a 5-digit window of an 8-digit module.
  const auto e = entries("  - { segment: Com1, pins: { data: 40, clk: 41, cs: 42 }, digits: 5, modules: 2 }\n");
  EXPECT_EQ(place(spec("segment.Com1", Binding::text), *c, e, &why)->digits, 5);
}

TEST(BoardChannels, ABoardsConfigAsEntriesToPaste) {
  std::string why;
  auto c = parse_board_config(
      "1.22.Btn1:8.24.26.1.Enc1:18.54.5.Pot1:3.13.Led1:6.9.Servo1:15.30.31.32.33.34.0.0.0.0.St1:"
      "16.0.40.42.41.10.1.Com1:7.39.16.2.Lcd1:15.5.6.0.0.0.2.0.1.0.Drv:16.254.2.0.3.7.1.Tm:",
      &why);
  ASSERT_TRUE(c) << why;
  std::vector<std::string> y;
  for (const auto& d : c->devices) y.push_back(board_entry_yaml(d));
  EXPECT_EQ(y[0], "{ button: Btn1, pin: 22 }");
  EXPECT_EQ(y[1], "{ encoder: Enc1, pins: [24, 26], type: 1 }");
  EXPECT_EQ(y[2], "{ analog: Pot1, pin: 54, sensitivity: 5 }");
  EXPECT_EQ(y[5], "{ stepper: St1, pins: [30, 31, 32, 33], home: 34 }");
  EXPECT_EQ(y[6], "{ segment: Com1, pins: { data: 40, clk: 41, cs: 42 }, brightness: 10 }");
  EXPECT_EQ(y[7], "{ lcd: Lcd1, address: 0x27, columns: 16, lines: 2 }");
  EXPECT_EQ(y[8], "{ stepper: Drv, pins: [5, 6], idle_off: true }");
  EXPECT_EQ(y[9], "{ segment: Tm, pins: { data: 2, clk: 3 }, chip: tm1637, digits: 6, brightness: 7 }");
  // And they read back as the same config.
  std::string board;
  for (const auto& s : y) board += "  - " + s + "\n";
  auto again = desired_config(entries(board), "MobiFlight Mega", &why);
  ASSERT_TRUE(again) << why;
  EXPECT_TRUE(again->same_as(*c)) << again->text();
}

TEST(BoardChannels, OfferedChannelsOfAConfig) {
  std::string why;
  auto c = parse_board_config("1.22.Btn1:8.24.26.1.Enc1:7.39.16.2.Lcd1:10.5.6.7.2.Sr1:", &why);
  auto offered = offered_channels(*c);
  std::vector<std::string> names;
  for (const auto& o : offered) names.push_back(o.name);
  EXPECT_EQ(names, (std::vector<std::string>{"button.Btn1", "encoder.Enc1", "encoder.Enc1.up", "encoder.Enc1.down", "lcd.Lcd1",
                                              "outputshifter.Sr1.0..15"}));
}

}  // namespace
}  // namespace pb::mobiflight
