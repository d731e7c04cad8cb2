#include "drivers/modbus/value_codec.hpp"

#include <bit>
#include <cmath>
#include <limits>

namespace pb::modbus {
namespace {

std::uint16_t swap_bytes(std::uint16_t w) { return std::uint16_t((w << 8) | (w >> 8)); }

// The word order only permutes: word i on the wire is word `index` of the big-endian value,
// possibly byte-swapped. Both directions use the same permutation (it is its own inverse).
std::uint16_t wire_to_value_word(std::span<const std::uint16_t> w, int n, int i, WordOrder o) {
  const bool reverse_words = o == WordOrder::CDAB || o == WordOrder::DCBA;
  const bool swap = o == WordOrder::BADC || o == WordOrder::DCBA;
  const std::uint16_t x = w[reverse_words ? n - 1 - i : i];
  return swap ? swap_bytes(x) : x;
}

std::uint64_t gather(std::span<const std::uint16_t> w, int n, WordOrder o) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 16) | wire_to_value_word(w, n, i, o);
  return v;
}

RawValue scatter(std::uint64_t v, int n, WordOrder o) {
  std::array<std::uint16_t, 4> be{};  // big-endian word order of the value
  for (int i = n - 1; i >= 0; --i, v >>= 16) be[i] = std::uint16_t(v & 0xffff);
  RawValue r;
  r.count = std::uint8_t(n);
  for (int i = 0; i < n; ++i) r.words[i] = wire_to_value_word(be, n, i, o);
  return r;
}

template <typename T>
T saturate(double x) {
  const double r = std::nearbyint(x);
  // Compare in double: the 64-bit limits are not exactly representable, and casting an
  // out-of-range double is undefined behaviour.
  if (r <= double(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
  if (r >= double(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
  return static_cast<T>(r);
}

}  // namespace

double decode_raw(std::span<const std::uint16_t> words, ValueType type, WordOrder order) {
  const int n = words_of(type);
  const std::uint64_t v = gather(words, n, order);
  switch (type) {
    case ValueType::boolean: return v ? 1.0 : 0.0;
    case ValueType::u16: return double(std::uint16_t(v));
    case ValueType::s16: return double(std::int16_t(std::uint16_t(v)));
    case ValueType::u32: return double(std::uint32_t(v));
    case ValueType::s32: return double(std::int32_t(std::uint32_t(v)));
    case ValueType::f32: return double(std::bit_cast<float>(std::uint32_t(v)));
    case ValueType::u64: return double(v);
    case ValueType::s64: return double(std::int64_t(v));
    case ValueType::f64: return std::bit_cast<double>(v);
  }
  return 0.0;
}

RawValue encode_raw(double raw, ValueType type, WordOrder order) {
  const int n = words_of(type);
  std::uint64_t v = 0;
  switch (type) {
    case ValueType::boolean: v = raw != 0.0 ? 1 : 0; break;
    case ValueType::u16: v = saturate<std::uint16_t>(raw); break;
    case ValueType::s16: v = std::uint16_t(saturate<std::int16_t>(raw)); break;
    case ValueType::u32: v = saturate<std::uint32_t>(raw); break;
    case ValueType::s32: v = std::uint32_t(saturate<std::int32_t>(raw)); break;
    case ValueType::f32: v = std::bit_cast<std::uint32_t>(float(raw)); break;
    case ValueType::u64: v = saturate<std::uint64_t>(raw); break;
    case ValueType::s64: v = std::uint64_t(saturate<std::int64_t>(raw)); break;
    case ValueType::f64: v = std::bit_cast<std::uint64_t>(raw); break;
  }
  return scatter(v, n, order);
}

double decode(const ChannelSettings& c, std::span<const std::uint16_t> words) {
  if (c.bit) return ((words[0] >> *c.bit) & 1u) ? 1.0 : 0.0;  // flags are not scaled
  if (is_bit_table(c.table)) return words[0] ? 1.0 : 0.0;
  return decode_raw(words, c.type, c.word_order) * c.scale + c.offset;
}

std::optional<RawValue> encode(const ChannelSettings& c, double value) {
  if (std::isnan(value)) return std::nullopt;
  if (c.bit || is_bit_table(c.table)) {
    RawValue r;
    r.count = 1;
    r.words[0] = value != 0.0 ? 1 : 0;
    return r;
  }
  return encode_raw((value - c.offset) / c.scale, c.type, c.word_order);
}

}  // namespace pb::modbus
