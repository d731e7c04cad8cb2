// The descriptor parser against real devices' descriptors and against malformed ones.
#include "drivers/hid/report_descriptor.hpp"

#include <gtest/gtest.h>

#include "real_descriptors.hpp"

namespace pb::hid {
namespace {

ReportDescriptor parse_ok(const std::vector<std::uint8_t>& b) {
  auto r = parse_report_descriptor(b);
  EXPECT_TRUE(r.descriptor) << r.error;
  return r.descriptor.value_or(ReportDescriptor{});
}

std::string parse_error(const std::vector<std::uint8_t>& b) {
  auto r = parse_report_descriptor(b);
  EXPECT_FALSE(r.descriptor);
  return r.error;
}

TEST(ReportDescriptor, SaitekGamepadReportLayouts) {
  auto d = parse_ok(testdata::saitek_gamepad);
  EXPECT_TRUE(d.uses_report_ids);
  ASSERT_NE(d.report(ReportType::input, 1), nullptr);
  EXPECT_EQ(d.report(ReportType::input, 1)->bits, 48u);  // X Y rudder throttle, 12 buttons, hat
  EXPECT_EQ(d.report(ReportType::input, 2)->bits, 16u);
  EXPECT_EQ(d.report(ReportType::output, 11)->bits, 64u);
  EXPECT_EQ(d.report(ReportType::input, 11), nullptr);
  EXPECT_EQ(d.application_usage(), make_usage(page::generic_desktop, 0x04));  // joystick
}

TEST(ReportDescriptor, SaitekGamepadHatHasNullStateAndPhysicalRange) {
  auto d = parse_ok(testdata::saitek_gamepad);
  const ReportItem* hat = nullptr;
  for (const auto& it : d.items)
    if (!it.usages.empty() && it.usages[0].first == make_usage(page::generic_desktop, 0x39)) hat = &it;
  ASSERT_NE(hat, nullptr);
  EXPECT_EQ(hat->bit_offset, 44u);
  EXPECT_EQ(hat->bit_size, 4u);
  EXPECT_TRUE(hat->has_null_state());
  EXPECT_EQ(hat->logical_min, 0);
  EXPECT_EQ(hat->logical_max, 7);
  EXPECT_EQ(hat->physical_max, 315);
  EXPECT_EQ(hat->unit, 0x44u);
}

TEST(ReportDescriptor, SaitekGamepadZeroBitConstantTakesNoSpace) {
  auto d = parse_ok(testdata::saitek_gamepad);
  // Report Size 0 x Report Count 1 between the buttons and the hat.
  const ReportItem& pad = d.items[5];
  EXPECT_TRUE(pad.is_constant());
  EXPECT_EQ(pad.bit_size, 0u);
  EXPECT_EQ(pad.bit_offset, 44u);
}

TEST(ReportDescriptor, SaitekGamepadFourByteLogicalMaximumAndUnitExponent) {
  auto d = parse_ok(testdata::saitek_gamepad);
  const ReportItem* dur = nullptr;
  for (const auto& it : d.items)
    if (it.type == ReportType::output && it.usage_at(0) == make_usage(0x0f, 0x50)) dur = &it;
  ASSERT_NE(dur, nullptr);
  EXPECT_EQ(dur->logical_max, 65534);
  EXPECT_EQ(dur->physical_max, 65534);
  EXPECT_EQ(dur->unit_exponent, -3);  // 0x55 0xfd: the low nibble, two's complement
  EXPECT_EQ(dur->bit_offset, 16u);
  EXPECT_EQ(dur->bit_size, 16u);
}

TEST(ReportDescriptor, SaitekGamepadCollectionsNest) {
  auto d = parse_ok(testdata::saitek_gamepad);
  ASSERT_GE(d.collections.size(), 4u);
  EXPECT_EQ(d.collections[0].kind, 1);  // application
  EXPECT_EQ(d.collections[0].parent, -1);
  EXPECT_EQ(d.collections[1].kind, 0);  // physical (pointer)
  EXPECT_EQ(d.collections[1].usage, make_usage(page::generic_desktop, 0x01));
  EXPECT_EQ(d.collections[1].parent, 0);
  EXPECT_EQ(d.collections[2].usage, make_usage(0x0f, 0x92));
}

TEST(ReportDescriptor, AsusGamepadSingleUsagesAndPageChangeMidItem) {
  auto d = parse_ok(testdata::asus_gamepad);
  const ReportItem& buttons = d.items[0];
  EXPECT_EQ(buttons.count, 11u);
  EXPECT_EQ(buttons.usage_count(), 11u);
  EXPECT_EQ(buttons.usage_at(2), make_usage(page::button, 4));
  EXPECT_EQ(buttons.usage_at(9), make_usage(page::consumer, 0x224));  // AC Back
  // Usage Page (Simulation) comes after X Y Z Rz in the same item: those stay Generic Desktop.
  const ReportItem& sticks = d.items[3];
  EXPECT_EQ(sticks.usage_at(3), make_usage(page::generic_desktop, 0x35));
  EXPECT_EQ(sticks.usage_at(4), make_usage(page::simulation, 0xc5));
  EXPECT_EQ(sticks.bit_offset, 16u);
  EXPECT_EQ(d.report(ReportType::input, 1)->bits, 64u);
  EXPECT_EQ(d.report(ReportType::output, 2)->bits, 8u);
  EXPECT_EQ(d.application_usage(), make_usage(page::generic_desktop, 0x05));  // gamepad
}

TEST(ReportDescriptor, ArduinoJoystickLibraryUnsignedSixteenBitAxes) {
  auto d = parse_ok(testdata::arduino_joystick_library);
  EXPECT_EQ(d.report(ReportType::input, 3)->bits, 27u * 8);
  const ReportItem& axes = d.items[3];
  EXPECT_EQ(axes.count, 6u);
  EXPECT_EQ(axes.bit_size, 16u);
  EXPECT_EQ(axes.logical_min, 0);
  EXPECT_EQ(axes.logical_max, 65535);
  EXPECT_FALSE(axes.is_signed());
  EXPECT_EQ(axes.bit_offset, 40u);
  EXPECT_EQ(axes.usage_at(5), make_usage(page::generic_desktop, 0x35));
}

TEST(ReportDescriptor, XboxEliteTenBitTriggersCrossBytes) {
  auto d = parse_ok(testdata::xbox_elite2);
  const ReportItem& brake = d.items[2];
  EXPECT_EQ(brake.usage_at(0), make_usage(page::simulation, 0xc5));
  EXPECT_EQ(brake.bit_offset, 64u);
  EXPECT_EQ(brake.bit_size, 10u);
  EXPECT_EQ(brake.logical_max, 1023);
  const ReportItem& hat = d.items[6];
  EXPECT_EQ(hat.logical_min, 1);
  EXPECT_EQ(hat.logical_max, 8);
  EXPECT_EQ(hat.bit_offset, 96u);
  EXPECT_EQ(d.report(ReportType::input, 1)->bits, 128u);
}

TEST(ReportDescriptor, BootKeyboardArrayAndLedOutputs) {
  auto d = parse_ok(testdata::boot_keyboard);
  EXPECT_FALSE(d.uses_report_ids);
  EXPECT_EQ(d.report(ReportType::input, 0)->bits, 64u);
  EXPECT_EQ(d.report(ReportType::output, 0)->bits, 8u);
  const ReportItem& keys = d.items.back();
  EXPECT_FALSE(keys.is_variable());
  EXPECT_EQ(keys.count, 6u);
  EXPECT_EQ(keys.usage_count(), 256u);
  EXPECT_EQ(keys.usage_at(4), make_usage(0x07, 0x04));  // 'a'
  EXPECT_EQ(keys.usage_at(256), std::nullopt);         // arrays do not repeat the last usage
}

TEST(ReportDescriptor, DiyButtonBoxUsageMinimumZero) {
  auto d = parse_ok(testdata::diy_button_box);
  EXPECT_FALSE(d.uses_report_ids);
  EXPECT_EQ(d.report(ReportType::input, 0)->bits, 40u);
  EXPECT_EQ(d.items[0].usage_at(0), make_usage(page::button, 0));
  EXPECT_EQ(d.items[0].usage_count(), 17u);  // 0..16 declared for 16 bits
  EXPECT_EQ(d.items[1].usage_at(0), make_usage(page::generic_desktop, 0x01));
  EXPECT_EQ(d.items[1].usage_at(1), make_usage(page::generic_desktop, 0x36));
}

TEST(ReportDescriptor, NegativeMaximumAfterNonNegativeMinimumIsUnsigned) {
  // Logical Min 0, Logical Max 0xFF (one byte, read signed -1): meant 255.
  std::vector<std::uint8_t> b = {0x05, 0x01, 0x09, 0x30, 0x15, 0x00, 0x25, 0xff, 0x75, 0x08, 0x95, 0x01, 0x81, 0x02};
  auto d = parse_ok(b);
  EXPECT_EQ(d.items[0].logical_max, 255);
  EXPECT_FALSE(d.items[0].is_signed());
}

TEST(ReportDescriptor, PushPopRestoresGlobals) {
  std::vector<std::uint8_t> b = {0x05, 0x01, 0x15, 0x81, 0x25, 0x7f, 0x75, 0x08, 0x95, 0x01,
                                 0xa4,                                      // push
                                 0x15, 0x00, 0x26, 0xff, 0x03, 0x75, 0x0a,  // change
                                 0x09, 0x30, 0x81, 0x02,
                                 0xb4,  // pop
                                 0x09, 0x31, 0x81, 0x02};
  auto d = parse_ok(b);
  ASSERT_EQ(d.items.size(), 2u);
  EXPECT_EQ(d.items[0].bit_size, 10u);
  EXPECT_EQ(d.items[0].logical_max, 1023);
  EXPECT_EQ(d.items[1].bit_size, 8u);
  EXPECT_EQ(d.items[1].logical_min, -127);
  EXPECT_EQ(d.items[1].bit_offset, 10u);
}

TEST(ReportDescriptor, LongItemIsSkipped) {
  std::vector<std::uint8_t> b = {0xfe, 0x02, 0x10, 0xaa, 0xbb, 0x05, 0x01, 0x09, 0x30, 0x75, 0x08, 0x95, 0x01, 0x81, 0x02};
  auto d = parse_ok(b);
  EXPECT_EQ(d.items.size(), 1u);
}

TEST(ReportDescriptorErrors, TruncatedItemNamesOffsetAndBytesMissing) {
  auto b = testdata::arduino_joystick_library;
  b.resize(75);  // inside 0x27 ff ff 00 00 (4-byte Logical Maximum)
  auto e = parse_error(b);
  EXPECT_NE(e.find("byte 72"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

TEST(ReportDescriptorErrors, UnclosedCollection) {
  auto b = testdata::asus_gamepad;
  b.pop_back();
  auto e = parse_error(b);
  EXPECT_NE(e.find("not closed"), std::string::npos) << e;
}

TEST(ReportDescriptorErrors, EndCollectionWithoutCollection) {
  auto e = parse_error({0x05, 0x01, 0xc0});
  EXPECT_NE(e.find("End Collection without"), std::string::npos) << e;
  EXPECT_NE(e.find("byte 2"), std::string::npos) << e;
}

TEST(ReportDescriptorErrors, PopWithoutPush) {
  auto e = parse_error({0x05, 0x01, 0xb4});
  EXPECT_NE(e.find("Pop without a matching Push"), std::string::npos) << e;
}

TEST(ReportDescriptorErrors, OversizedReportCount) {
  // 8 bits x 65535 elements = 65535 bytes, over the kernel's 16384.
  auto e = parse_error({0x75, 0x08, 0x96, 0xff, 0xff, 0x81, 0x02});
  EXPECT_NE(e.find("at most 16384"), std::string::npos) << e;
}

TEST(ReportDescriptorErrors, OversizedReportSize) {
  auto e = parse_error({0x76, 0x00, 0x02, 0x95, 0x01, 0x81, 0x02});  // 512-bit elements
  EXPECT_NE(e.find("Report Size 512"), std::string::npos) << e;
}

TEST(ReportDescriptorErrors, ReportIdZeroAndIdAfterUnnumberedFields) {
  EXPECT_NE(parse_error({0x85, 0x00}).find("Report ID 0 is not valid"), std::string::npos);
  auto e = parse_error({0x75, 0x08, 0x95, 0x01, 0x81, 0x02, 0x85, 0x01});
  EXPECT_NE(e.find("ambiguous"), std::string::npos) << e;
}

TEST(ReportDescriptorErrors, UsageMaximumBelowMinimum) {
  auto e = parse_error({0x05, 0x09, 0x19, 0x08, 0x29, 0x01});
  EXPECT_NE(e.find("below Usage Minimum"), std::string::npos) << e;
}

TEST(ReportDescriptorErrors, EveryPrefixOfRealDescriptorsEitherParsesOrSaysWhy) {
  for (const auto* full : {&testdata::saitek_gamepad, &testdata::asus_gamepad, &testdata::arduino_joystick_library,
                           &testdata::xbox_elite2, &testdata::boot_keyboard, &testdata::diy_button_box}) {
    for (std::size_t n = 0; n < full->size(); ++n) {
      std::vector<std::uint8_t> b(full->begin(), full->begin() + long(n));
      auto r = parse_report_descriptor(b);
      if (!r.descriptor) {
        EXPECT_FALSE(r.error.empty());
      }
    }
  }
}

}  // namespace
}  // namespace pb::hid
