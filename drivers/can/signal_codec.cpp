#include "drivers/can/signal_codec.hpp"

#include <algorithm>
#include <cmath>

namespace pb::can {

bool fits(const BitField& f, std::size_t payload_bytes) {
  if (f.length == 0 || f.length > 64) return false;
  const std::size_t bits = payload_bytes * 8;
  if (f.start_bit >= bits) return false;
  if (f.order == ByteOrder::intel) return f.start_bit + f.length <= bits;
  // Motorola: the LSB lands `length - 1` steps down the sawtooth; compute its byte directly.
  // Bits left in the start byte: (start_bit % 8) + 1; the rest fill whole following bytes.
  const unsigned in_first = f.start_bit % 8 + 1;
  if (f.length <= in_first) return true;
  const unsigned rest = f.length - in_first;
  const std::size_t last_byte = f.start_bit / 8 + (rest + 7) / 8;
  return last_byte < payload_bytes;
}

std::uint64_t extract_raw(std::span<const std::uint8_t> p, const BitField& f) {
  std::uint64_t raw = 0;
  for_each_bit(f, [&](unsigned bit) { raw = (raw << 1) | ((p[bit / 8] >> (bit % 8)) & 1u); });
  return raw;
}

void insert_raw(std::span<std::uint8_t> p, const BitField& f, std::uint64_t raw) {
  // for_each_bit goes MSB first, so the field's bit index counts down from length - 1.
  unsigned i = f.length;
  for_each_bit(f, [&](unsigned bit) {
    --i;
    const auto mask = static_cast<std::uint8_t>(1u << (bit % 8));
    if ((raw >> i) & 1u) p[bit / 8] = static_cast<std::uint8_t>(p[bit / 8] | mask);
    else p[bit / 8] = static_cast<std::uint8_t>(p[bit / 8] & ~mask);
  });
}

namespace {

std::uint64_t mask_of(unsigned length) { return length >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << length) - 1; }

}  // namespace

double to_physical(std::uint64_t raw, unsigned length, const Scaling& s) {
  raw &= mask_of(length);
  double r;
  if (s.is_signed && length < 64 && (raw >> (length - 1)) & 1u) r = static_cast<double>(static_cast<std::int64_t>(raw | ~mask_of(length)));
  else if (s.is_signed) r = static_cast<double>(static_cast<std::int64_t>(raw));
  else r = static_cast<double>(raw);
  return r * s.scale + s.offset;
}

std::uint64_t to_raw(double physical, unsigned length, const Scaling& s) {
  if (std::isnan(physical)) physical = s.min.value_or(s.offset);
  if (s.min) physical = std::max(physical, *s.min);
  if (s.max) physical = std::min(physical, *s.max);
  const double steps = std::round((physical - s.offset) / (s.scale == 0 ? 1 : s.scale));
  // Saturate in double before converting: out-of-range double->int conversion is UB.
  double lo, hi;
  if (s.is_signed) {
    lo = -std::ldexp(1.0, static_cast<int>(length) - 1);
    hi = std::ldexp(1.0, static_cast<int>(length) - 1) - 1;
  } else {
    lo = 0;
    hi = std::ldexp(1.0, static_cast<int>(length)) - 1;
  }
  const double c = std::clamp(steps, lo, hi);
  if (s.is_signed) {
    // 2^63 - 1 is not representable as double; clamp at the largest double below 2^63.
    const double v = std::min(c, 9223372036854774784.0);
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(v)) & mask_of(length);
  }
  return static_cast<std::uint64_t>(std::min(c, 18446744073709549568.0)) & mask_of(length);
}

}  // namespace pb::can
