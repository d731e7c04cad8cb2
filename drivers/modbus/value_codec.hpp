#pragma once
// Registers <-> engineering values. Pure: no I/O, no libmodbus.
//
// Decoding takes the raw words as they arrived (register `address` first) and the channel's
// type and word order; the engineering value is raw * scale + offset. Encoding inverts that,
// rounds to the nearest integer for integer types and saturates at the type's range, so a
// value beyond it writes the nearest representable one instead of wrapping around.
#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "drivers/modbus/settings.hpp"

namespace pb::modbus {

// The words one channel puts on the wire (up to four registers, or one bit as 0/1).
struct RawValue {
  std::array<std::uint16_t, 4> words{};
  std::uint8_t count = 0;
  bool operator==(const RawValue&) const = default;
};

// The value the words of a `type` channel carry, before scale and offset. `words` holds at
// least span_of() words in wire order.
double decode_raw(std::span<const std::uint16_t> words, ValueType type, WordOrder order);
// Raw words for `raw` (already unscaled); integers are rounded and saturated.
RawValue encode_raw(double raw, ValueType type, WordOrder order);

// With the channel's scale, offset and bit: `words` starts at the channel's address.
double decode(const ChannelSettings& c, std::span<const std::uint16_t> words);
// nullopt for NaN (nothing sensible to put on a device).
std::optional<RawValue> encode(const ChannelSettings& c, double value);

}  // namespace pb::modbus
