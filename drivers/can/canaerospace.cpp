#include "drivers/can/canaerospace.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace pb::can::cas {

namespace {

struct TypeInfo {
  const char* name;
  unsigned size;
};
// Indexed by the data type code (CANaerospace v1.7, table 3-2).
constexpr std::array<TypeInfo, 32> kTypes = {{
    {"NODATA", 0}, {"ERROR", 4},  {"FLOAT", 4},   {"LONG", 4},    {"ULONG", 4},   {"BLONG", 4},
    {"SHORT", 2},  {"USHORT", 2}, {"BSHORT", 2},  {"CHAR", 1},    {"UCHAR", 1},   {"BCHAR", 1},
    {"SHORT2", 4}, {"USHORT2", 4}, {"BSHORT2", 4}, {"CHAR4", 4},   {"UCHAR4", 4},  {"BCHAR4", 4},
    {"CHAR2", 2},  {"UCHAR2", 2}, {"BCHAR2", 2},  {"MEMID", 4},   {"CHKSUM", 4},  {"ACHAR", 1},
    {"ACHAR2", 2}, {"ACHAR4", 4}, {"CHAR3", 3},   {"UCHAR3", 3},  {"BCHAR3", 3},  {"ACHAR3", 3},
    {"DOUBLEH", 4}, {"DOUBLEL", 4},
}};

}  // namespace

std::optional<unsigned> data_size(std::uint8_t type) {
  if (type >= kTypes.size()) return std::nullopt;
  return kTypes[type].size;
}

const char* data_type_name(std::uint8_t type) { return type < kTypes.size() ? kTypes[type].name : nullptr; }

std::optional<DataType> data_type_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kTypes.size(); ++i) {
    const std::string_view n = kTypes[i].name;
    if (n.size() == name.size() &&
        std::equal(n.begin(), n.end(), name.begin(), [](char a, char b) { return a == std::toupper(static_cast<unsigned char>(b)); }))
      return static_cast<DataType>(i);
  }
  return std::nullopt;
}

bool is_scalar(DataType t) {
  switch (t) {
    case DataType::float_: case DataType::long_: case DataType::ulong: case DataType::blong:
    case DataType::short_: case DataType::ushort: case DataType::bshort:
    case DataType::char_: case DataType::uchar: case DataType::bchar:
      return true;
    default:
      return false;
  }
}

IdClass id_class(std::uint32_t id) {
  if (id <= 127) return IdClass::emergency_event;
  if (id <= 199) return IdClass::node_service_high;
  if (id <= 299) return IdClass::user_defined_high;
  if (id <= 1799) return IdClass::normal_operation;
  if (id <= 1899) return IdClass::user_defined_low;
  if (id <= 1999) return IdClass::debug_service;
  if (id <= 2031) return IdClass::node_service_low;
  return IdClass::invalid;
}

const char* to_string(IdClass c) {
  switch (c) {
    case IdClass::emergency_event: return "emergency event data (EED)";
    case IdClass::node_service_high: return "high priority node service data (NSH)";
    case IdClass::user_defined_high: return "high priority user-defined data (UDH)";
    case IdClass::normal_operation: return "normal operation data (NOD)";
    case IdClass::user_defined_low: return "low priority user-defined data (UDL)";
    case IdClass::debug_service: return "debug service data (DSD)";
    case IdClass::node_service_low: return "low priority node service data (NSL)";
    case IdClass::invalid: break;
  }
  return "not a CANaerospace identifier";
}

const char* to_string(DecodeError e) {
  switch (e) {
    case DecodeError::too_short: return "shorter than the 4-byte CANaerospace header";
    case DecodeError::unknown_type: return "data type without a known size";
    case DecodeError::wrong_length: return "length does not match the data type";
  }
  return "?";
}

Decoded parse(std::uint32_t can_id, std::span<const std::uint8_t> p) {
  if (p.size() < 4) return {std::nullopt, DecodeError::too_short};
  const auto size = data_size(p[1]);
  if (!size) return {std::nullopt, DecodeError::unknown_type};
  if (p.size() != 4 + *size) return {std::nullopt, DecodeError::wrong_length};
  Message m{can_id, p[0], p[1], p[2], p[3], 0};
  for (unsigned i = 0; i < *size; ++i) m.data = (m.data << 8) | p[4 + i];
  return {m, DecodeError::too_short};
}

std::optional<double> value_of(const Message& m) {
  if (m.data_type >= kTypes.size() || !is_scalar(static_cast<DataType>(m.data_type))) return std::nullopt;
  switch (static_cast<DataType>(m.data_type)) {
    case DataType::float_: return static_cast<double>(std::bit_cast<float>(m.data));
    case DataType::long_: return static_cast<double>(static_cast<std::int32_t>(m.data));
    case DataType::short_: return static_cast<double>(static_cast<std::int16_t>(m.data & 0xffffu));
    case DataType::char_: return static_cast<double>(static_cast<std::int8_t>(m.data & 0xffu));
    default: return static_cast<double>(m.data);  // unsigned and bit-field types
  }
}

std::size_t serialize(const Message& m, std::span<std::uint8_t> out) {
  const unsigned size = data_size(m.data_type).value_or(4);
  out[0] = m.node_id;
  out[1] = m.data_type;
  out[2] = m.service_code;
  out[3] = m.message_code;
  for (unsigned i = 0; i < size; ++i) out[4 + i] = static_cast<std::uint8_t>(m.data >> (8 * (size - 1 - i)));
  return 4 + size;
}

namespace {

template <class T>
std::uint32_t saturate(double v) {
  const double lo = static_cast<double>(std::numeric_limits<T>::min());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  if (std::isnan(v)) v = 0;
  const auto x = static_cast<T>(std::clamp(std::round(v), lo, hi));
  return static_cast<std::uint32_t>(static_cast<std::make_unsigned_t<T>>(x));
}

}  // namespace

std::uint32_t data_for(DataType t, double value) {
  switch (t) {
    case DataType::float_: return std::bit_cast<std::uint32_t>(static_cast<float>(value));
    case DataType::long_: return saturate<std::int32_t>(value);
    case DataType::ulong: case DataType::blong: return saturate<std::uint32_t>(value);
    case DataType::short_: return saturate<std::int16_t>(value);
    case DataType::ushort: case DataType::bshort: return saturate<std::uint16_t>(value);
    case DataType::char_: return saturate<std::int8_t>(value);
    case DataType::uchar: case DataType::bchar: return saturate<std::uint8_t>(value);
    default: return 0;
  }
}

const std::vector<NamedId>& named_ids() {
  // CANaerospace v1.7 normal-operation data, the part cockpit panels use (design/hardware-notes.md).
  // SI units (m/s, m, deg, hPa); controls -1..1. Only ids checked against the spec notes.
  static const std::vector<NamedId> ids = {
      {"pitch", 311, DataType::float_},
      {"roll", 312, DataType::float_},
      {"altitude_rate", 314, DataType::float_},
      {"indicated_airspeed", 315, DataType::float_},
      {"true_airspeed", 316, DataType::float_},
      {"mach_number", 318, DataType::float_},
      {"baro_correction", 319, DataType::float_},
      {"baro_corrected_altitude", 320, DataType::float_},
      {"heading", 321, DataType::float_},
      {"pitch_control", 400, DataType::float_},
      {"roll_control", 401, DataType::float_},
      {"yaw_control", 403, DataType::float_},
      {"throttle_lever_1", 414, DataType::float_},
      {"throttle_lever_2", 415, DataType::float_},
      {"throttle_lever_3", 416, DataType::float_},
      {"throttle_lever_4", 417, DataType::float_},
      {"flaps_lever", 430, DataType::float_},
      {"n1_1", 500, DataType::float_},
      {"n1_2", 501, DataType::float_},
      {"n1_3", 502, DataType::float_},
      {"n1_4", 503, DataType::float_},
      {"fuel_flow_1", 524, DataType::float_},
      {"fuel_flow_2", 525, DataType::float_},
      {"fuel_flow_3", 526, DataType::float_},
      {"fuel_flow_4", 527, DataType::float_},
      {"com_1_frequency", 1100, DataType::float_},
      {"com_2_frequency", 1101, DataType::float_},
      {"com_3_frequency", 1102, DataType::float_},
      {"com_4_frequency", 1103, DataType::float_},
      {"vor_ils_1_frequency", 1104, DataType::float_},
      {"vor_ils_2_frequency", 1105, DataType::float_},
      {"vor_ils_3_frequency", 1106, DataType::float_},
      {"vor_ils_4_frequency", 1107, DataType::float_},
      {"transponder_1_code", 1116, DataType::float_},
      {"transponder_2_code", 1117, DataType::float_},
      {"transponder_3_code", 1118, DataType::float_},
      {"transponder_4_code", 1119, DataType::float_},
      {"gear_lever", 1175, DataType::float_},
  };
  return ids;
}

const NamedId* find_named(std::string_view name) {
  for (const auto& n : named_ids())
    if (n.name == name) return &n;
  return nullptr;
}

const NamedId* find_named(std::uint32_t can_id) {
  for (const auto& n : named_ids())
    if (n.can_id == can_id) return &n;
  return nullptr;
}

std::uint8_t MessageCounter::next(std::uint32_t can_id) {
  for (auto& [id, code] : codes_)
    if (id == can_id) return ++code;  // wraps 255 -> 0 (uint8_t)
  codes_.emplace_back(can_id, 0);
  return 0;
}

}  // namespace pb::can::cas
