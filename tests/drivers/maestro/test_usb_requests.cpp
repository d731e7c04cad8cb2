// The native USB request table (Usc.cs setTarget/setSpeed/setAcceleration, getVariables) and the
// decoding of GET_VARIABLES / GET_SERVO_SETTINGS answers laid out as Usc_protocol.cs says.
#include "drivers/maestro/usb_requests.hpp"

#include <gtest/gtest.h>

namespace pb::maestro {
namespace {

TEST(MaestroUsbRequests, ProductIdsGiveModelsAndChannelCounts) {
  ASSERT_EQ(models().size(), 4u);
  EXPECT_EQ(model_by_product_id(0x0089)->channels, 6u);
  EXPECT_EQ(model_by_product_id(0x008a)->channels, 12u);
  EXPECT_EQ(model_by_product_id(0x008b)->channels, 18u);
  EXPECT_EQ(model_by_product_id(0x008c)->channels, 24u);
  EXPECT_EQ(model_by_product_id(0x0088), nullptr);  // the Micro Maestro's bootloader
  EXPECT_EQ(model_by_name("mini18")->product_id, 0x008b);
  EXPECT_EQ(model_by_name("maxi"), nullptr);
}

TEST(MaestroUsbRequests, SetRequestsAreVendorOutToTheDevice) {
  EXPECT_EQ(set_target_request(3, 6000), (ControlRequest{0x40, 0x85, 6000, 3, 0}));
  EXPECT_EQ(set_speed_request(3, 20), (ControlRequest{0x40, 0x84, 20, 3, 0}));
  EXPECT_EQ(set_acceleration_request(3, 5), (ControlRequest{0x40, 0x84, 5, 0x83, 0}));
  EXPECT_EQ(clear_errors_request(), (ControlRequest{0x40, 0x86, 0, 0, 0}));
}

TEST(MaestroUsbRequests, MicroMaestroPollsWithOneGetVariables) {
  const auto r = poll_requests(*model_by_name("micro6"));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0], (ControlRequest{0xC0, 0x83, 0, 0, 140}));
}

TEST(MaestroUsbRequests, MiniMaestroPollsVariablesThenServoSettings) {
  const auto r = poll_requests(*model_by_name("mini12"));
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0], (ControlRequest{0xC0, 0x83, 0, 0, 8}));
  EXPECT_EQ(r[1], (ControlRequest{0xC0, 0x87, 0, 0, 12 * 7}));
}

TEST(MaestroUsbRequests, DecodesMicroVariables) {
  std::vector<std::uint8_t> v(140, 0xEE);
  v[2] = 0x20, v[3] = 0x01;          // errors 0x0120
  v[98 + 0] = 0x70, v[98 + 1] = 0x17;  // servo 0 position 6000
  v[98 + 7 * 5] = 0x10, v[98 + 7 * 5 + 1] = 0x0F;  // servo 5 position 3856
  std::string why;
  auto s = decode_poll(*model_by_name("micro6"), {v}, why);
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->errors, 0x0120);
  ASSERT_EQ(s->positions.size(), 6u);
  EXPECT_EQ(s->positions[0], 6000);
  EXPECT_EQ(s->positions[5], 3856);
}

TEST(MaestroUsbRequests, DecodesMiniVariablesAndServoSettings) {
  std::vector<std::uint8_t> vars = {0, 0, 0x01, 0x00, 0, 0, 1, 0};
  std::vector<std::uint8_t> servos(12 * 7, 0);
  servos[7 * 11] = 0xA0, servos[7 * 11 + 1] = 0x0F;  // servo 11: 4000
  std::string why;
  auto s = decode_poll(*model_by_name("mini12"), {vars, servos}, why);
  ASSERT_TRUE(s) << why;
  EXPECT_EQ(s->errors, 1);
  EXPECT_EQ(s->positions.at(11), 4000);
}

TEST(MaestroUsbRequests, ShortAnswersAreRejectedWithTheSizes) {
  std::string why;
  EXPECT_FALSE(decode_poll(*model_by_name("micro6"), {std::vector<std::uint8_t>(100)}, why));
  EXPECT_EQ(why, "short answer to request 0x83: 100 of 140 bytes");
  EXPECT_FALSE(decode_poll(*model_by_name("mini12"), {std::vector<std::uint8_t>(8)}, why));
  EXPECT_EQ(why, "expected 2 answers, got 1");
}

}  // namespace
}  // namespace pb::maestro
