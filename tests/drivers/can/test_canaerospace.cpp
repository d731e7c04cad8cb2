// The CANaerospace profile against messages written out by hand from the v1.7 layout:
// [node id, data type, service code, message code, data big-endian].
#include "drivers/can/canaerospace.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace pb::can::cas {
namespace {

TEST(CanAerospace, ParsesAFloatAirspeed) {
  // Node 10 sends indicated airspeed (315) = 120.5 (0x42F10000), message code 5.
  const std::vector<std::uint8_t> p = {0x0A, 0x02, 0x00, 0x05, 0x42, 0xF1, 0x00, 0x00};
  auto d = parse(315, p);
  ASSERT_TRUE(d.message);
  EXPECT_EQ(d.message->node_id, 10);
  EXPECT_EQ(d.message->data_type, 2);
  EXPECT_EQ(d.message->service_code, 0);
  EXPECT_EQ(d.message->message_code, 5);
  EXPECT_EQ(d.message->data, 0x42F10000u);
  EXPECT_DOUBLE_EQ(*value_of(*d.message), 120.5);
}

TEST(CanAerospace, IntegerTypesKeepTheirSign) {
  const std::vector<std::uint8_t> s = {0x01, 0x06, 0x00, 0x00, 0xFF, 0xFE};  // SHORT -2
  EXPECT_DOUBLE_EQ(*value_of(*parse(400, s).message), -2.0);
  const std::vector<std::uint8_t> us = {0x01, 0x07, 0x00, 0x00, 0xFF, 0xFE};  // USHORT 65534
  EXPECT_DOUBLE_EQ(*value_of(*parse(400, us).message), 65534.0);
  const std::vector<std::uint8_t> l = {0x01, 0x03, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0x9C};  // LONG -100
  EXPECT_DOUBLE_EQ(*value_of(*parse(400, l).message), -100.0);
  const std::vector<std::uint8_t> c = {0x01, 0x09, 0x00, 0x00, 0x80};  // CHAR -128
  EXPECT_DOUBLE_EQ(*value_of(*parse(400, c).message), -128.0);
  const std::vector<std::uint8_t> uc = {0x01, 0x0A, 0x00, 0x00, 0x80};  // UCHAR 128
  EXPECT_DOUBLE_EQ(*value_of(*parse(400, uc).message), 128.0);
}

TEST(CanAerospace, MalformedMessagesSayWhy) {
  const std::vector<std::uint8_t> short_header = {0x01, 0x02, 0x00};
  EXPECT_EQ(parse(315, short_header).error, DecodeError::too_short);
  const std::vector<std::uint8_t> float_in_6 = {0x01, 0x02, 0x00, 0x00, 0x42, 0xF1};
  EXPECT_FALSE(parse(315, float_in_6).message);
  EXPECT_EQ(parse(315, float_in_6).error, DecodeError::wrong_length);
  const std::vector<std::uint8_t> user_type = {0x01, 150, 0x00, 0x00, 1, 2, 3, 4};
  EXPECT_EQ(parse(315, user_type).error, DecodeError::unknown_type);
}

TEST(CanAerospace, MultiValueTypesCarryNoSingleNumber) {
  const std::vector<std::uint8_t> p = {0x01, 0x0C, 0x00, 0x00, 0, 1, 0, 2};  // SHORT2
  auto d = parse(400, p);
  ASSERT_TRUE(d.message);
  EXPECT_FALSE(value_of(*d.message));
}

TEST(CanAerospace, SerializesAHeadingByteExact) {
  // Heading (321) = 270.0 (0x43870000) from node 0x21, message code 0xFF.
  Message m{321, 0x21, static_cast<std::uint8_t>(DataType::float_), 0, 0xFF, data_for(DataType::float_, 270.0)};
  std::array<std::uint8_t, 8> out{};
  ASSERT_EQ(serialize(m, out), 8u);
  const std::array<std::uint8_t, 8> expect = {0x21, 0x02, 0x00, 0xFF, 0x43, 0x87, 0x00, 0x00};
  EXPECT_EQ(out, expect);
  Message s{400, 0x21, static_cast<std::uint8_t>(DataType::ushort), 0, 1, data_for(DataType::ushort, 1000)};
  EXPECT_EQ(serialize(s, out), 6u);
  EXPECT_EQ(out[4], 0x03);
  EXPECT_EQ(out[5], 0xE8);
}

TEST(CanAerospace, DataForSaturatesIntegers) {
  EXPECT_EQ(data_for(DataType::short_, -40000), 0x8000u);
  EXPECT_EQ(data_for(DataType::ushort, 70000), 0xFFFFu);
  EXPECT_EQ(data_for(DataType::long_, -1), 0xFFFFFFFFu);
  EXPECT_EQ(data_for(DataType::uchar, -3), 0u);
  EXPECT_EQ(data_for(DataType::char_, 2.6), 3u);
}

TEST(CanAerospace, IdClassBoundaries) {
  EXPECT_EQ(id_class(0), IdClass::emergency_event);
  EXPECT_EQ(id_class(127), IdClass::emergency_event);
  EXPECT_EQ(id_class(128), IdClass::node_service_high);
  EXPECT_EQ(id_class(200), IdClass::user_defined_high);
  EXPECT_EQ(id_class(300), IdClass::normal_operation);
  EXPECT_EQ(id_class(1799), IdClass::normal_operation);
  EXPECT_EQ(id_class(1800), IdClass::user_defined_low);
  EXPECT_EQ(id_class(1900), IdClass::debug_service);
  EXPECT_EQ(id_class(2031), IdClass::node_service_low);
  EXPECT_EQ(id_class(2032), IdClass::invalid);
}

TEST(CanAerospace, NamedIdentifiers) {
  const std::pair<const char*, std::uint32_t> named[] = {
      {"indicated_airspeed", 315},
      {"true_airspeed", 316},
      {"heading", 321},
      {"baro_corrected_altitude", 320},
      {"altitude_rate", 314},
      {"pitch", 311},
      {"roll", 312},
      {"throttle_lever_4", 417},
      {"flaps_lever", 430},
      {"gear_lever", 1175},
      {"n1_3", 502},
      {"com_2_frequency", 1101},
  };
  for (const auto& [name, id] : named) {
    ASSERT_NE(find_named(name), nullptr) << name;
    EXPECT_EQ(find_named(name)->can_id, id) << name;
  }
  EXPECT_EQ(find_named(321u)->name, "heading");
  EXPECT_EQ(find_named("airspeed"), nullptr);
  for (const auto& n : named_ids()) EXPECT_EQ(id_class(n.can_id), IdClass::normal_operation) << n.name;
}

TEST(CanAerospace, DataTypeNames) {
  EXPECT_EQ(data_type_from_name("float"), DataType::float_);
  EXPECT_EQ(data_type_from_name("USHORT"), DataType::ushort);
  EXPECT_FALSE(data_type_from_name("DOUBLE"));
  EXPECT_STREQ(data_type_name(10), "UCHAR");
  EXPECT_EQ(data_type_name(200), nullptr);
}

TEST(CanAerospace, MessageCodeRollsOverPerIdentifier) {
  MessageCounter c;
  EXPECT_EQ(c.next(315), 0);
  EXPECT_EQ(c.next(315), 1);
  EXPECT_EQ(c.next(321), 0);
  for (int i = 2; i < 256; ++i) c.next(315);
  EXPECT_EQ(c.next(315), 0);  // 255 -> 0
}

}  // namespace
}  // namespace pb::can::cas
