// Encoding output reports (LEDs, force-feedback parameters) from channel values.
#include "drivers/hid/report_encoder.hpp"

#include <gtest/gtest.h>

#include "parsed_device.hpp"
#include "real_descriptors.hpp"

namespace pb::hid {
namespace {

using test::Device;

using Bytes = std::vector<std::uint8_t>;

TEST(ReportEncoder, AsusLedsCoalesceIntoOneReport) {
  Device dev(testdata::asus_gamepad, /*input=*/false);
  ReportEncoder enc(dev.d, dev.channels);
  EXPECT_TRUE(enc.set(dev.ch("led.2"), 1.0));
  EXPECT_TRUE(enc.set(dev.ch("led.4"), 0.7));
  EXPECT_TRUE(enc.set(dev.ch("led.1"), 0.2));  // below 0.5: off
  auto out = enc.take_dirty();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].type, ReportType::output);
  EXPECT_EQ(out[0].bytes, (Bytes{0x02, 0x0a}));
  EXPECT_TRUE(enc.take_dirty().empty());
  EXPECT_TRUE(enc.set(dev.ch("led.2"), 0.0));  // the other LEDs keep their state
  out = enc.take_dirty();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].bytes, (Bytes{0x02, 0x08}));
}

TEST(ReportEncoder, InputChannelsAreNotWritable) {
  Device dev(testdata::asus_gamepad, /*input=*/false);
  ReportEncoder enc(dev.d, dev.channels);
  EXPECT_FALSE(enc.set(std::uint32_t(find_channel(dev.channels, "axis.X", true)), 1.0));
  EXPECT_TRUE(enc.take_dirty().empty());
}

TEST(ReportEncoder, UnnumberedReportsStartWithZero) {
  Device dev(testdata::boot_keyboard, /*input=*/false);
  ReportEncoder enc(dev.d, dev.channels);
  ASSERT_TRUE(enc.set(dev.ch("led.2"), 1));  // Caps Lock
  auto out = enc.take_dirty();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].bytes, (Bytes{0x00, 0x02}));
}

TEST(ReportEncoder, MultiBitFieldsScaleClampAndRound) {
  Device dev(testdata::saitek_gamepad, /*input=*/false);
  ReportEncoder enc(dev.d, dev.channels);
  ASSERT_TRUE(enc.set(dev.ch("usage.0x000f.0x0050.raw"), 1000.4));  // 16 bits at bit 16
  ASSERT_TRUE(enc.set(dev.ch("usage.0x000f.0x0053"), 0.5));         // 0..10 -> 5
  ASSERT_TRUE(enc.set(dev.ch("usage.0x000f.0x00a7.raw"), 1e9));     // clamped to 65534
  ASSERT_TRUE(enc.set(dev.ch("usage.0x000f.0x0022"), -3));          // clamped to 0
  auto out = enc.take_dirty();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 11);
  EXPECT_EQ(out[0].bytes, (Bytes{0x0b, 0x00, 0x05, 0xe8, 0x03, 0x00, 0x00, 0xfe, 0xff}));
}

TEST(ReportEncoder, AllReturnsEveryOutputReportForResend) {
  Device dev(testdata::saitek_gamepad, /*input=*/false);
  ReportEncoder enc(dev.d, dev.channels);
  auto all = enc.all();
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].bytes.size(), 9u);
}

}  // namespace
}  // namespace pb::hid
