// The firmware's command set: each host command as the firmware's handlers read it
// (firmware/src/*: the order of the readInt16Arg()/readStringArg() calls), and each board
// event parsed from the lines its handlers send.
#include "drivers/mobiflight/protocol.hpp"

#include <gtest/gtest.h>

namespace pb::mobiflight {
namespace {

std::string cmd(void (*f)(std::string&)) {
  std::string out;
  f(out);
  return out;
}

TEST(Commands, ConfigAndIdentity) {
  EXPECT_EQ(cmd(get_info), "9;");
  EXPECT_EQ(cmd(get_config), "12;");
  EXPECT_EQ(cmd(reset_config), "13;");
  EXPECT_EQ(cmd(save_config), "14;");
  EXPECT_EQ(cmd(activate_config), "16;");
  EXPECT_EQ(cmd(trigger), "23;");
  EXPECT_EQ(cmd(gen_new_serial), "20;");
  EXPECT_EQ(cmd(reset_board), "24;");
  std::string out;
  set_config(out, "1.22.Btn1:3.13.Led1:");
  set_power_saving(out, false);
  set_name(out, "Overhead");
  EXPECT_EQ(out, "11,1.22.Btn1:3.13.Led1:;18,0;19,Overhead;");
}

TEST(Commands, OutputsAddressDevicesByIndex) {
  std::string out;
  set_pin(out, 0, 255);
  set_servo(out, 1, 90);
  set_stepper(out, 0, -1200);
  reset_stepper(out, 0);
  set_zero_stepper(out, 2);
  set_stepper_speed_accel(out, 0, 600, 1200);
  EXPECT_EQ(out, "2,0,255;4,1,90;3,0,-1200;21,0;22,2;31,0,600,1200;");
}

TEST(Commands, SegmentsLcdAndShiftRegisters) {
  std::string out;
  set_module(out, 0, 0, "  118250", 4, 255);  // LedSegment::OnSetModule: module, sub, text, points, mask
  set_module_brightness(out, 0, 1, 12);
  set_module_single_segment(out, 0, 0, "3|9", true);
  set_lcd(out, 0, "COM1 118,250;x/y");
  set_shift_register_pins(out, 1, "3|5", false);
  EXPECT_EQ(out, "1,0,0,  118250,4,255;26,0,1,12;33,0,0,3|9,1;25,0,COM1 118/,250/;x//y;27,1,3|5,0;");
}

Message msg(int id, std::vector<std::string> args) { return Message{id, std::move(args)}; }

TEST(Events, InputsFromTheFirmwaresHandlers) {
  std::string why;
  auto b = parse_event(msg(7, {"Btn1", "0"}), &why);
  ASSERT_TRUE(b) << why;
  EXPECT_TRUE(std::get<ButtonEvent>(*b).pressed);  // btnOnPress = 0
  EXPECT_FALSE(std::get<ButtonEvent>(*parse_event(msg(7, {"Btn1", "1"}), &why)).pressed);

  // MFEncoder: encLeft 0, encLeftFast 1, encRight 2, encRightFast 3.
  auto left = std::get<EncoderEvent>(*parse_event(msg(6, {"Enc1", "0"}), &why));
  EXPECT_EQ(left.detents, -1);
  EXPECT_FALSE(left.fast);
  auto right_fast = std::get<EncoderEvent>(*parse_event(msg(6, {"Enc1", "3"}), &why));
  EXPECT_EQ(right_fast.detents, 1);
  EXPECT_TRUE(right_fast.fast);
  EXPECT_TRUE(std::get<EncoderEvent>(*parse_event(msg(6, {"Enc1", "1"}), &why)).fast);

  EXPECT_EQ(std::get<AnalogEvent>(*parse_event(msg(28, {"Pot1", "512"}), &why)).value, 512);
  auto sh = std::get<InputShifterEvent>(*parse_event(msg(29, {"Sh1", "12", "0"}), &why));
  EXPECT_EQ(sh.pin, 12);
  EXPECT_TRUE(sh.pressed);
  auto mux = std::get<DigInMuxEvent>(*parse_event(msg(30, {"Mux1", "15", "1"}), &why));
  EXPECT_EQ(mux.channel, 15);
  EXPECT_FALSE(mux.pressed);
}

TEST(Events, AnswersAndStatus) {
  std::string why;
  auto info = parse_event(msg(10, {"MobiFlight Mega", "Cockpit", "SN-CB1-568", "3.1.1", "3.1.1"}), &why);
  ASSERT_TRUE(info);
  auto bi = board_info(std::get<InfoEvent>(*info));
  ASSERT_TRUE(bi);
  EXPECT_EQ(bi->serial, "SN-CB1-568");
  EXPECT_EQ(bi->name, "Cockpit");
  EXPECT_FALSE(board_info(InfoEvent{{"1.22.Btn1:"}}));  // the kGetConfig answer is one argument
  EXPECT_EQ(std::get<StatusEvent>(*parse_event(msg(5, {"na"}), &why)).text, "na");
  EXPECT_TRUE(std::holds_alternative<ConfigActivatedEvent>(*parse_event(msg(17, {"OK"}), &why)));
  EXPECT_TRUE(std::holds_alternative<ConfigSavedEvent>(*parse_event(msg(15, {"OK"}), &why)));
  EXPECT_TRUE(std::holds_alternative<RetriggerDoneEvent>(*parse_event(msg(34, {}), &why)));
  EXPECT_EQ(std::get<DebugEvent>(*parse_event(msg(255, {"Load config"}), &why)).text, "Load config");
}

TEST(Events, WhatABoardDoesNotSendIsRefusedWithAReason) {
  std::string why;
  EXPECT_FALSE(parse_event(msg(2, {"0", "1"}), &why));
  EXPECT_NE(why.find("not one a MobiFlight board sends"), std::string::npos);
  EXPECT_FALSE(parse_event(msg(7, {"Btn1"}), &why));
  EXPECT_NE(why.find("has 1 arguments, expected 2"), std::string::npos);
  EXPECT_FALSE(parse_event(msg(7, {"Btn1", "2"}), &why));
  EXPECT_FALSE(parse_event(msg(6, {"Enc1", "4"}), &why));
  EXPECT_FALSE(parse_event(msg(28, {"Pot1", "1024"}), &why));
  EXPECT_FALSE(parse_event(msg(28, {"Pot1", "x"}), &why));
  EXPECT_FALSE(parse_event(msg(29, {"Sh1", "300", "0"}), &why));
  EXPECT_FALSE(parse_event(msg(30, {"Mux1", "1"}), &why));
}

}  // namespace
}  // namespace pb::mobiflight
