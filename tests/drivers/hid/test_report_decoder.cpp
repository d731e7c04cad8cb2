// Decoding sample reports of real devices into channel values.
#include "drivers/hid/report_decoder.hpp"

#include <gtest/gtest.h>

#include "parsed_device.hpp"
#include "real_descriptors.hpp"

namespace pb::hid {
namespace {

using test::Device;

TEST(ReportDecoder, ArduinoJoystickLibraryReport) {
  Device dev(testdata::arduino_joystick_library);
  ReportDecoder dec(dev.d, dev.channels);
  std::vector<std::uint8_t> rep = {0x03,
                                   0x01, 0x00, 0x00, 0x80,  // buttons 1 and 32
                                   0x82,                    // hat 1 = 2 (east), hat 2 = 8 (released)
                                   0xff, 0xff, 0x00, 0x00, 0x00, 0x80, 0x34, 0x12, 0, 0, 0, 0,  // X Y Z Rx Ry Rz
                                   0x10, 0x00, 0, 0, 0, 0, 0, 0, 0xff, 0xff};  // rudder .. steering
  auto r = dec.decode(rep);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.report_id, 3);
  EXPECT_EQ(dec.value(dev.ch("button.1")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("button.2")), 0.0);
  EXPECT_EQ(dec.value(dev.ch("button.32")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("hat.1")), 90.0);
  EXPECT_EQ(dec.value(dev.ch("hat.2")), -1.0);  // 8 is outside 0..7: released
  EXPECT_EQ(dec.value(dev.ch("hat.1.raw")), 2.0);
  EXPECT_EQ(dec.value(dev.ch("axis.X")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("axis.Y")), 0.0);
  EXPECT_DOUBLE_EQ(dec.value(dev.ch("axis.Z")), 32768.0 / 65535.0);
  EXPECT_EQ(dec.value(dev.ch("axis.RX.raw")), 0x1234);
  EXPECT_EQ(dec.value(dev.ch("sim.rudder.raw")), 16.0);
  EXPECT_EQ(dec.value(dev.ch("sim.steering")), 1.0);
  EXPECT_EQ(r.channels.size(), 32u + 2 * 2 + 11 * 2);
}

TEST(ReportDecoder, XboxEliteTenBitTriggersAndHatOneToEight) {
  Device dev(testdata::xbox_elite2);
  ReportDecoder dec(dev.d, dev.channels);
  std::vector<std::uint8_t> rep(17, 0);
  rep[0] = 0x01;
  rep[1 + 8] = 0xff;  // brake = 1023: bits 64..73
  rep[1 + 9] = 0x03;
  rep[1 + 11] = 0x02;  // accelerator = 512: bits 80..89
  rep[1 + 12] = 0x03;  // hat = 3
  rep[1 + 13] = 0x01;  // button 1
  rep[1 + 15] = 0x01;  // AC Back
  auto r = dec.decode(rep);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(dec.value(dev.ch("sim.brake.raw")), 1023.0);
  EXPECT_EQ(dec.value(dev.ch("sim.brake")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("sim.accelerator.raw")), 512.0);
  EXPECT_EQ(dec.value(dev.ch("hat.1")), 90.0);  // logical 1..8 over 0..315 degrees
  EXPECT_EQ(dec.value(dev.ch("button.1")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("usage.0x000c.0x0224")), 1.0);
  rep[1 + 12] = 0x00;  // null state
  ASSERT_TRUE(dec.decode(rep).ok);
  EXPECT_EQ(dec.value(dev.ch("hat.1")), -1.0);
}

TEST(ReportDecoder, SaitekGamepadHatSharesAByteWithButtons) {
  Device dev(testdata::saitek_gamepad);
  ReportDecoder dec(dev.d, dev.channels);
  // X=0x80 Y=0 rudder=0xff throttle=0x40, buttons 1 and 12, hat 2 (high nibble of byte 5).
  std::vector<std::uint8_t> rep = {0x01, 0x80, 0x00, 0xff, 0x40, 0x01, 0x28};
  auto r = dec.decode(rep);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(dec.value(dev.ch("axis.X")), 128.0 / 255.0);
  EXPECT_EQ(dec.value(dev.ch("sim.rudder")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("sim.throttle.raw")), 64.0);
  EXPECT_EQ(dec.value(dev.ch("button.1")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("button.4")), 0.0);
  EXPECT_EQ(dec.value(dev.ch("button.12")), 1.0);  // bit 43: low nibble of 0x28
  EXPECT_EQ(dec.value(dev.ch("hat.1")), 90.0);
  // Report 2 carries other channels; report 1's values hold.
  auto r2 = dec.decode(std::vector<std::uint8_t>{0x02, 0x03, 0x7f});
  ASSERT_TRUE(r2.ok) << r2.error;
  EXPECT_EQ(dec.value(dev.ch("usage.0x000f.0x00a0")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("usage.0x000f.0x0022.raw")), 127.0);
  EXPECT_EQ(dec.value(dev.ch("axis.X.raw")), 128.0);
}

TEST(ReportDecoder, DiyButtonBoxWithoutReportIds) {
  Device dev(testdata::diy_button_box);
  ReportDecoder dec(dev.d, dev.channels);
  auto r = dec.decode(std::vector<std::uint8_t>{0x02, 0x80, 0x10, 0xff, 0x00});  // bits 1 and 15
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(dec.value(dev.ch("button.1")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("button.15")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("button.2")), 0.0);
  EXPECT_EQ(dec.value(dev.ch("usage.0x0001.0x0001.raw")), 16.0);
  EXPECT_EQ(dec.value(dev.ch("slider.1")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("slider.2")), 0.0);
}

TEST(ReportDecoder, SignedFieldsSignExtendAcrossBytes) {
  // X, Y: 8-bit -127..127; Z: 12-bit -2047..2047 starting at bit 16.
  std::vector<std::uint8_t> b = {0x05, 0x01, 0x09, 0x30, 0x09, 0x31, 0x15, 0x81, 0x25, 0x7f, 0x75, 0x08, 0x95, 0x02,
                                 0x81, 0x02, 0x09, 0x32, 0x16, 0x01, 0xf8, 0x26, 0xff, 0x07, 0x75, 0x0c, 0x95, 0x01,
                                 0x81, 0x02, 0x75, 0x04, 0x81, 0x03};
  Device dev(b);
  ReportDecoder dec(dev.d, dev.channels);
  auto r = dec.decode(std::vector<std::uint8_t>{0x81, 0x7f, 0x00, 0x08});  // X=-127 Y=127 Z=0x800=-2048
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(dec.value(dev.ch("axis.X.raw")), -127.0);
  EXPECT_EQ(dec.value(dev.ch("axis.X")), -1.0);
  EXPECT_EQ(dec.value(dev.ch("axis.Y")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("axis.Z.raw")), -2048.0);
  EXPECT_EQ(dec.value(dev.ch("axis.Z")), -1.0);  // clamped
  ASSERT_TRUE(dec.decode(std::vector<std::uint8_t>{0x00, 0x00, 0xff, 0x03}).ok);  // Z = 0x3ff
  EXPECT_EQ(dec.value(dev.ch("axis.Z.raw")), 1023.0);
}

TEST(ReportDecoder, KeyboardArrayTurnsIntoPerKeyBooleans) {
  Device dev(testdata::boot_keyboard);
  ReportDecoder dec(dev.d, dev.channels);
  auto r = dec.decode(std::vector<std::uint8_t>{0x02, 0x00, 0x04, 0x05, 0, 0, 0, 0});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(dec.value(dev.ch("usage.0x0007.0x00e1")), 1.0);  // left shift
  EXPECT_EQ(dec.value(dev.ch("usage.0x0007.0x0004")), 1.0);  // a
  EXPECT_EQ(dec.value(dev.ch("usage.0x0007.0x0005")), 1.0);  // b
  EXPECT_EQ(dec.value(dev.ch("usage.0x0007.0x0006")), 0.0);
  ASSERT_TRUE(dec.decode(std::vector<std::uint8_t>{0, 0, 0, 0, 0, 0, 0, 0}).ok);
  EXPECT_EQ(dec.value(dev.ch("usage.0x0007.0x0004")), 0.0);
}

TEST(ReportDecoder, NullStateHoldsTheLastValue) {
  // A 4-bit value 1..8 with null state, not a hat: out of range means "no value now".
  std::vector<std::uint8_t> b = {0x05, 0x01, 0x09, 0x36, 0x15, 0x01, 0x25, 0x08, 0x75, 0x08, 0x95, 0x01, 0x81, 0x42};
  Device dev(b);
  ReportDecoder dec(dev.d, dev.channels);
  ASSERT_TRUE(dec.decode(std::vector<std::uint8_t>{0x08}).ok);
  EXPECT_TRUE(dec.present(dev.ch("slider.1")));
  EXPECT_EQ(dec.value(dev.ch("slider.1")), 1.0);
  ASSERT_TRUE(dec.decode(std::vector<std::uint8_t>{0x00}).ok);
  EXPECT_FALSE(dec.present(dev.ch("slider.1")));
  EXPECT_EQ(dec.value(dev.ch("slider.1")), 1.0);
}

TEST(ReportDecoder, SetWantedDecodesOnlyThoseChannels) {
  Device dev(testdata::arduino_joystick_library);
  ReportDecoder dec(dev.d, dev.channels);
  std::vector<std::uint32_t> wanted = {dev.ch("axis.Y"), dev.ch("button.3")};
  dec.set_wanted(wanted);
  std::vector<std::uint8_t> rep(28, 0xff);
  rep[0] = 0x03;
  auto r = dec.decode(rep);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_EQ(dec.value(dev.ch("axis.Y")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("axis.X")), 0.0);  // not wanted: never decoded
}

// Issue 13, point 7: a short report was dropped; the kernel's HID core zero-fills it, and so
// does the decoder (saying how many bytes were missing).
TEST(ReportDecoderErrors, AShortReportIsDecodedZeroFilled) {
  Device dev(testdata::arduino_joystick_library);
  ReportDecoder dec(dev.d, dev.channels);
  std::vector<std::uint8_t> full(28, 0xff);
  full[0] = 0x03;
  ASSERT_TRUE(dec.decode(full).ok);
  EXPECT_EQ(dec.value(dev.ch("axis.X")), 1.0);
  auto short_r = dec.decode(std::vector<std::uint8_t>{0x03, 0x01, 0x02});  // buttons 1 and 10
  ASSERT_TRUE(short_r.ok);
  EXPECT_EQ(short_r.padded, 25u);
  EXPECT_NE(short_r.error.find("input report 3 has 2 data bytes, the descriptor says 27"), std::string::npos)
      << short_r.error;
  EXPECT_EQ(dec.value(dev.ch("button.1")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("button.10")), 1.0);
  EXPECT_EQ(dec.value(dev.ch("button.2")), 0.0);
  EXPECT_EQ(dec.value(dev.ch("axis.X")), 0.0);  // the missing bytes read as zero, not as before
  EXPECT_EQ(dec.decode(full).padded, 0u);
  EXPECT_EQ(dec.report_bytes(3), 27u);
  EXPECT_EQ(dec.report_ids(), (std::vector<std::uint8_t>{3}));
}

TEST(ReportDecoderErrors, UnknownIdAndEmptyReportAreErrors) {
  Device dev(testdata::arduino_joystick_library);
  ReportDecoder dec(dev.d, dev.channels);
  auto unknown = dec.decode(std::vector<std::uint8_t>{0x07, 0, 0, 0});
  EXPECT_FALSE(unknown.ok);
  EXPECT_NE(unknown.error.find("input report id 7 is not in the report descriptor"), std::string::npos);
  EXPECT_FALSE(dec.decode(std::vector<std::uint8_t>{}).ok);
}

TEST(ReportDecoderErrors, LongerReportIsDecodedFromItsStart) {
  Device dev(testdata::boot_keyboard);
  ReportDecoder dec(dev.d, dev.channels);
  std::vector<std::uint8_t> rep(64, 0);
  rep[2] = 0x04;
  ASSERT_TRUE(dec.decode(rep).ok);
  EXPECT_EQ(dec.value(dev.ch("usage.0x0007.0x0004")), 1.0);
}

}  // namespace
}  // namespace pb::hid
