#pragma once
// The fuzzers' way to take structure from their input: one byte at a time, 0 once it is used up
// (so every input, however short, describes a complete case).
#include <cstdint>
#include <span>

namespace pb::fuzz {

struct ByteReader {
  std::span<const std::uint8_t> d;
  std::uint8_t next() {
    if (d.empty()) return 0;
    const std::uint8_t b = d[0];
    d = d.subspan(1);
    return b;
  }
};

}  // namespace pb::fuzz
