#pragma once
// CANaerospace (Stock Flight Systems, v1.7): the message layout, the data types, the id classes
// and the normal-operation identifiers by name. Pure: no I/O.
//
// Every CANaerospace message is a standard (11-bit) frame whose payload is
//   byte 0 node id, byte 1 data type, byte 2 service code, byte 3 message code, bytes 4.. data
// with the data big-endian. The message code is a rolling counter (0..255) per identifier, so
// a receiver sees lost or repeated messages; the frame length is 4 + the data type's size.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pb::can::cas {

enum class DataType : std::uint8_t {
  nodata = 0,
  error = 1,
  float_ = 2,
  long_ = 3,
  ulong = 4,
  blong = 5,
  short_ = 6,
  ushort = 7,
  bshort = 8,
  char_ = 9,
  uchar = 10,
  bchar = 11,
  short2 = 12,
  ushort2 = 13,
  bshort2 = 14,
  char4 = 15,
  uchar4 = 16,
  bchar4 = 17,
  char2 = 18,
  uchar2 = 19,
  bchar2 = 20,
  memid = 21,
  chksum = 22,
  achar = 23,
  achar2 = 24,
  achar4 = 25,
  char3 = 26,
  uchar3 = 27,
  bchar3 = 28,
  achar3 = 29,
  doubleh = 30,
  doublel = 31,
};

// Size of the data field in bytes (0..4); nullopt for reserved (32..99) and user-defined
// (100..255) codes, whose size the profile cannot know.
std::optional<unsigned> data_size(std::uint8_t type);
// "FLOAT", "USHORT", ...; nullptr for codes without a name.
const char* data_type_name(std::uint8_t type);
std::optional<DataType> data_type_from_name(std::string_view name);  // case-insensitive
// The types that carry one number and so map onto one channel.
bool is_scalar(DataType t);

enum class IdClass : std::uint8_t {
  emergency_event,         // 0-127     EED
  node_service_high,       // 128-199   NSH
  user_defined_high,       // 200-299   UDH
  normal_operation,        // 300-1799  NOD
  user_defined_low,        // 1800-1899 UDL
  debug_service,           // 1900-1999 DSD
  node_service_low,        // 2000-2031 NSL
  invalid,                 // > 2031 (not an 11-bit id)
};
IdClass id_class(std::uint32_t can_id);
const char* to_string(IdClass c);

struct Message {
  std::uint32_t can_id = 0;
  std::uint8_t node_id = 0;
  std::uint8_t data_type = 0;
  std::uint8_t service_code = 0;
  std::uint8_t message_code = 0;
  std::uint32_t data = 0;  // the data bytes, big-endian, right-aligned
};

enum class DecodeError : std::uint8_t { too_short, unknown_type, wrong_length };
const char* to_string(DecodeError e);

struct Decoded {
  std::optional<Message> message;
  DecodeError error = DecodeError::too_short;
};
// Parses a received payload; checks the length against the data type.
Decoded parse(std::uint32_t can_id, std::span<const std::uint8_t> payload);
// The number a scalar message carries (FLOAT as IEEE-754 single, the integer types with their
// sign); nullopt for types that carry no single number (SHORT2, CHAR4, ...).
std::optional<double> value_of(const Message& m);

// Fills `out` (at least 8 bytes) and returns the payload length (4 + data size).
std::size_t serialize(const Message& m, std::span<std::uint8_t> out);
// The data field for `value` in a scalar type: rounded and saturated for the integer types.
std::uint32_t data_for(DataType t, double value);

struct NamedId {
  std::string_view name;  // channel "canaerospace.<name>"
  std::uint32_t can_id;
  DataType type;          // the type the profile sends it in
};
// The normal-operation identifiers the profile knows by name.
const std::vector<NamedId>& named_ids();
const NamedId* find_named(std::string_view name);
const NamedId* find_named(std::uint32_t can_id);

// Rolling message codes: one counter per identifier a node sends.
class MessageCounter {
 public:
  std::uint8_t next(std::uint32_t can_id);

 private:
  std::vector<std::pair<std::uint32_t, std::uint8_t>> codes_;
};

}  // namespace pb::can::cas
