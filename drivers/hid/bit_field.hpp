#pragma once
// Little-endian bit fields as HID lays them out: bit 0 is the least significant bit of byte 0,
// a field may start at any bit and span bytes. Callers check bounds (offset + size within the
// buffer) before calling; sizes are 1..32.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace pb::hid {

inline std::uint32_t extract_bits(const std::uint8_t* data, std::uint32_t bit_offset, std::uint32_t bit_size) {
  const std::uint8_t* p = data + (bit_offset >> 3);
  unsigned shift = bit_offset & 7;
  unsigned bytes = (shift + bit_size + 7) >> 3;  // at most 5
  std::uint64_t v = 0;
  for (unsigned i = 0; i < bytes; ++i) v |= std::uint64_t(p[i]) << (8 * i);
  v >>= shift;
  return bit_size >= 32 ? std::uint32_t(v) : std::uint32_t(v & ((1ull << bit_size) - 1));
}

// The same, with the buffer's size known: one unaligned 8-byte load when it fits (the common
// case for every field but the last few bytes of a report).
inline std::uint32_t extract_bits(const std::uint8_t* data, std::size_t size, std::uint32_t bit_offset,
                                  std::uint32_t bit_size) {
  std::size_t byte = bit_offset >> 3;
  if (byte + 8 > size) return extract_bits(data, bit_offset, bit_size);
  std::uint64_t v;
  std::memcpy(&v, data + byte, 8);  // little-endian host (x86-64, arm64 Linux)
  v >>= (bit_offset & 7);
  return bit_size >= 32 ? std::uint32_t(v) : std::uint32_t(v & ((1ull << bit_size) - 1));
}

inline std::int32_t sign_extend(std::uint32_t v, std::uint32_t bit_size) {
  if (bit_size >= 32) return std::int32_t(v);
  std::uint32_t sign = 1u << (bit_size - 1);
  return std::int32_t((v ^ sign) - sign);
}

inline void insert_bits(std::uint8_t* data, std::uint32_t bit_offset, std::uint32_t bit_size, std::uint32_t value) {
  for (std::uint32_t i = 0; i < bit_size; ++i) {
    std::uint32_t bit = bit_offset + i;
    std::uint8_t mask = std::uint8_t(1u << (bit & 7));
    if ((value >> i) & 1u)
      data[bit >> 3] |= mask;
    else
      data[bit >> 3] &= std::uint8_t(~mask);
  }
}

}  // namespace pb::hid
