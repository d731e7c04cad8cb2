// The board's config text (firmware/src/Config.cpp readConfigFromMemory): parsed, rebuilt,
// compared, split into kSetConfig chunks; analog pin numbers per board type.
#include "drivers/mobiflight/board_config.hpp"

#include <gtest/gtest.h>

namespace pb::mobiflight {
namespace {

BoardConfig parse(std::string_view text) {
  std::string why;
  auto c = parse_board_config(text, &why);
  EXPECT_TRUE(c) << why;
  return c.value_or(BoardConfig{});
}

TEST(BoardConfig, EveryEntryKindRoundTrips) {
  const std::string text =
      "1.22.Btn1:8.24.26.1.Enc1:18.54.5.Pot1:3.13.Led1:6.9.Servo1:15.30.31.32.33.34.0.0.0.0.St1:"
      "16.0.40.42.41.10.1.Com1:7.39.16.2.Lcd1:10.5.6.7.1.Sr1:12.8.9.10.2.Sh1:14.50.2.3.4.5.2.Mux1:"
      "2.44.45.Old1:11.55.3.Pot2:4.1.2.3.15.2.Seg0:5.1.2.3.4.St0:9.1.2.3.4.5.St9:17.1.2|3.a|b.Custom:";
  auto c = parse(text);
  ASSERT_EQ(c.devices.size(), 17u);
  EXPECT_EQ(c.text(), text);
  EXPECT_EQ(c.devices[0].kind(), DeviceKind::button);
  EXPECT_EQ(c.devices[0].fields, (std::vector<std::string>{"22"}));
  EXPECT_EQ(c.devices[1].kind(), DeviceKind::encoder);
  EXPECT_EQ(c.devices[5].fields.size(), 9u);  // with the connector's profile id
  EXPECT_EQ(c.devices[6].kind(), DeviceKind::segment);
  EXPECT_EQ(c.devices[16].kind(), DeviceKind::other);
  EXPECT_EQ(c.devices[16].fields, (std::vector<std::string>{"1", "2|3", "a|b"}));
}

TEST(BoardConfig, IndicesCountDevicesOfOneKindInConfigOrder) {
  auto c = parse("3.13.Led1:1.22.Btn1:3.12.Led2:4.1.2.3.15.1.SegOld:16.0.40.42.41.10.1.SegNew:15.30.31.32.33.0.0.0.0.St:5.1.2.3.4.StOld:");
  EXPECT_EQ(c.find(DeviceKind::output, "Led2")->index, 1);
  EXPECT_EQ(c.find(DeviceKind::segment, "SegNew")->index, 1);  // type 4 and type 16 share the modules
  EXPECT_EQ(c.find(DeviceKind::stepper, "StOld")->index, 1);
  EXPECT_FALSE(c.find(DeviceKind::output, "Btn1"));
  EXPECT_EQ(c.summary(), "output Led1, button Btn1, output Led2, segment SegOld, segment SegNew, stepper St, stepper StOld");
}

TEST(BoardConfig, StepperWithoutProfileAndNamesWithDots) {
  auto c = parse("15.30.31.32.33.34.0.0.0.St1:1.22.My.Button:");
  EXPECT_EQ(c.devices[0].fields.size(), 8u);
  EXPECT_EQ(c.devices[0].name, "St1");
  EXPECT_EQ(c.devices[1].name, "My.Button");  // the firmware reads a name up to ':'
}

TEST(BoardConfig, SameDevicesIgnoreTheStepperProfile) {
  auto a = parse("15.30.31.32.33.34.0.0.0.2.St1:1.22.Btn1:");
  auto b = parse("15.30.31.32.33.34.0.0.0.St1:1.22.Btn1:");
  EXPECT_TRUE(a.same_as(b));
  EXPECT_FALSE(a.same_as(parse("15.30.31.32.33.34.0.0.0.St1:1.23.Btn1:")));
  EXPECT_FALSE(a.same_as(parse("1.22.Btn1:15.30.31.32.33.34.0.0.0.St1:")));  // order is the indices
  EXPECT_FALSE(a.same_as(parse("15.30.31.32.33.34.0.0.0.St1:")));
  EXPECT_TRUE(parse("").same_as(BoardConfig{}));
}

TEST(BoardConfig, MalformedTextNamesTheEntry) {
  std::string why;
  EXPECT_FALSE(parse_board_config("1.22.Btn1:3.13", &why));
  EXPECT_EQ(why, "entry 2 '3.13:': not ended by ':'");
  EXPECT_FALSE(parse_board_config("1.Btn1:", &why));
  EXPECT_NE(why.find("has 1 fields, expected 1 and a name"), std::string::npos);
  EXPECT_FALSE(parse_board_config("x.1.B:", &why));
  EXPECT_NE(why.find("the type is not a number"), std::string::npos);
  EXPECT_FALSE(parse_board_config("1.300.B:", &why));
  EXPECT_NE(why.find("'300' is not a number 0..255"), std::string::npos);
  EXPECT_FALSE(parse_board_config(":", &why));
  auto unknown = parse_board_config("99.1.2.Future:", &why);  // a newer firmware's type: kept as text
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->text(), "99.1.2.Future:");
}

TEST(BoardConfig, ChunksAreWholeEntriesWithinTheLimit) {
  auto c = parse("1.22.Btn1:1.23.Btn2:1.24.Btn3:3.13.Led1:");
  auto chunks = config_chunks(c, 21);
  EXPECT_EQ(chunks, (std::vector<std::string>{"1.22.Btn1:1.23.Btn2:", "1.24.Btn3:3.13.Led1:"}));
  EXPECT_EQ(config_chunks(c, 9).size(), 4u);  // one entry is one chunk at least
  EXPECT_TRUE(config_chunks(BoardConfig{}, 91).empty());
}

TEST(BoardConfig, DeviceNames) {
  std::string why;
  EXPECT_TRUE(valid_device_name("Btn_1-A", &why));
  EXPECT_FALSE(valid_device_name("", &why));
  EXPECT_FALSE(valid_device_name("a.b", &why));
  EXPECT_NE(why.find("'.'"), std::string::npos);
  EXPECT_FALSE(valid_device_name("a,b", &why));
  EXPECT_FALSE(valid_device_name("a:b", &why));
  EXPECT_FALSE(valid_device_name("a/b", &why));
  EXPECT_FALSE(valid_device_name(std::string(33, 'x'), &why));
  EXPECT_FALSE(valid_device_name("\xc3\xa9", &why));
}

TEST(BoardConfig, AnalogPinsAndCapacityPerBoardType) {
  EXPECT_EQ(analog_pin("MobiFlight Mega", 0), 54);
  EXPECT_EQ(analog_pin("MobiFlight Mega", 15), 69);
  EXPECT_FALSE(analog_pin("MobiFlight Mega", 16));
  EXPECT_EQ(analog_pin("MobiFlight Uno", 5), 19);
  EXPECT_EQ(analog_pin("MobiFlight Nano", 7), 21);
  EXPECT_FALSE(analog_pin("MobiFlight Uno", 8));
  EXPECT_EQ(analog_pin("MobiFlight Micro", 0), 18);
  EXPECT_FALSE(analog_pin("Some Board", 0));
  EXPECT_EQ(config_capacity("MobiFlight Mega"), 1496u);
  EXPECT_EQ(config_capacity("MobiFlight Uno"), 286u);
  EXPECT_FALSE(config_capacity("Some Board"));
}

}  // namespace
}  // namespace pb::mobiflight
