// libFuzzer: CAN frames from the bus through signal decoding and CANaerospace. The first bytes
// describe a frame layout (up to 8 signals: start bit, length, byte order, sign, scale, an
// optional multiplexer page), as a user's panel file could; a layout check_layout accepts is
// then fed the rest of the input as received payloads, decoded, re-encoded and decoded again.
// The same bytes go through cas::parse with a CAN id from the input. Checked: no
// crash, no sanitizer report, a decoded value is finite, an accepted layout's signals fit.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "byte_reader.hpp"

#include "drivers/can/canaerospace.hpp"
#include "drivers/can/frame_codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pb::can;
  if (size == 0) return 0;
  pb::fuzz::ByteReader in{{data, size}};
  FrameSpec spec;
  spec.id = {static_cast<std::uint32_t>(in.next()) << 3, false};
  spec.length = std::size_t(in.next() % 9);
  if (in.next() & 1) spec.length = 8 + std::size_t(in.next() % 57);  // CAN FD sizes too
  const unsigned signals = in.next() % 9;
  for (unsigned i = 0; i < signals; ++i) {
    SignalSpec s;
    s.name = "s" + std::to_string(i);
    s.field.start_bit = in.next() * 2u;  // up to bit 510 (64 bytes)
    s.field.length = 1 + in.next() % 64;
    const std::uint8_t flags = in.next();
    s.field.order = flags & 1 ? ByteOrder::motorola : ByteOrder::intel;
    s.scaling.is_signed = flags & 2;
    s.scaling.scale = (flags & 4) ? 0.5 : (flags & 8 ? -0.25 : 1.0);
    s.scaling.offset = double(std::int8_t(in.next()));
    if (flags & 16) s.is_multiplexer = true;
    if (flags & 32) s.mux_value = in.next() % 4;
    if (flags & 64) s.scaling.min = -100.0, s.scaling.max = 100.0;
    spec.signals.push_back(std::move(s));
  }
  const bool valid = check_layout(spec).empty();
  if (valid) {
    for (const auto& s : spec.signals)
      if (!fits(s.field, spec.length)) __builtin_trap();  // accepted, yet past the frame
    FrameCodec codec(spec);
    std::span<const std::uint8_t> rest = in.d;
    while (spec.length > 0 && rest.size() >= spec.length) {
      const auto payload = rest.subspan(0, spec.length);
      codec.decode(payload, [&](std::size_t i, double v) {
        if (!std::isfinite(v)) __builtin_trap();
        (void)codec.set(i, v);
      });
      codec.decode(codec.bytes(), [&](std::size_t, double v) {
        if (!std::isfinite(v)) __builtin_trap();
      });
      rest = rest.subspan(spec.length);
    }
    codec.clear();
  }
  // CANaerospace: any id, any payload up to 8 bytes.
  const std::uint32_t can_id = (std::uint32_t(data[0]) << 3) | std::uint32_t(size % 8);
  const auto payload = std::span<const std::uint8_t>(data, std::min<std::size_t>(size, 8));
  const auto decoded = cas::parse(can_id, payload);
  (void)cas::to_string(cas::id_class(can_id));
  if (decoded.message) {
    if (auto v = cas::value_of(*decoded.message)) (void)*v;
    std::uint8_t out[8] = {};
    (void)cas::serialize(*decoded.message, out);
  }
  return 0;
}
