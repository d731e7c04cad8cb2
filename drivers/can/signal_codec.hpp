#pragma once
// A CAN signal: a bit field of a frame's payload with a linear physical mapping, as a DBC file
// describes it. Pure: no I/O, no allocation on the decode/encode paths.
//
// Bit numbering follows DBC: bit n is bit (n % 8) of byte (n / 8), bit 0 the byte's LSB.
//  * Intel (little-endian, DBC "@1"): start_bit is the signal's LSB; higher bits go up the
//    numbering and so spill into the following bytes.
//  * Motorola (big-endian, DBC "@0"): start_bit is the signal's MSB; going towards the LSB the
//    bit number falls inside a byte and, after bit 0 of a byte, continues at bit 7 of the next
//    byte (the "sawtooth" a DBC editor shows).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace pb::can {

enum class ByteOrder : std::uint8_t { intel, motorola };

struct BitField {
  unsigned start_bit = 0;  // DBC convention, see above
  unsigned length = 1;     // 1..64
  ByteOrder order = ByteOrder::intel;
};

// True if every bit of `f` lies inside a payload of `payload_bytes` bytes.
bool fits(const BitField& f, std::size_t payload_bytes);

// Calls visit(bit_number) for each bit of the field from MSB to LSB. Used for overlap checks.
template <class F>
void for_each_bit(const BitField& f, F&& visit) {
  if (f.order == ByteOrder::intel) {
    for (unsigned i = f.length; i-- > 0;) visit(f.start_bit + i);
    return;
  }
  unsigned bit = f.start_bit;
  for (unsigned i = 0; i < f.length; ++i) {
    visit(bit);
    bit = (bit % 8 == 0) ? bit + 15 : bit - 1;
  }
}

// The field's raw bits (unsigned, right-aligned). The field must fit the payload.
std::uint64_t extract_raw(std::span<const std::uint8_t> payload, const BitField& f);
// Writes the low `length` bits of `raw` into the field, leaving every other bit unchanged.
void insert_raw(std::span<std::uint8_t> payload, const BitField& f, std::uint64_t raw);

struct Scaling {
  bool is_signed = false;  // two's complement over `length` bits
  double scale = 1;
  double offset = 0;
  std::optional<double> min, max;  // physical limits: encode clamps to them
};

// physical = raw * scale + offset
double to_physical(std::uint64_t raw, unsigned length, const Scaling& s);
// The raw value for `physical`: clamped to [min, max], rounded to the nearest step, then
// saturated to what `length` bits can hold (so a value never wraps into another one).
std::uint64_t to_raw(double physical, unsigned length, const Scaling& s);

}  // namespace pb::can
