#include "drivers/can/frame_codec.hpp"
#include "core/diag/plural.hpp"

#include <bitset>

namespace pb::can {

std::vector<LayoutProblem> check_layout(const FrameSpec& spec) {
  std::vector<LayoutProblem> problems;
  std::optional<std::size_t> mux;
  for (std::size_t i = 0; i < spec.signals.size(); ++i) {
    const auto& s = spec.signals[i];
    if (!fits(s.field, spec.length)) {
      problems.push_back({i, "signal '" + s.name + "' (start bit " + std::to_string(s.field.start_bit) + ", length " +
                                 std::to_string(s.field.length) + ") runs past the frame's " +
                                 count_of(spec.length, "byte") + " (bits 0.." +
                                 std::to_string(spec.length * 8 - 1) + ")"});
      continue;
    }
    if (s.is_multiplexer) {
      if (mux) problems.push_back({i, "signal '" + s.name + "': the frame already has a multiplexer, '" +
                                          spec.signals[*mux].name + "'"});
      else mux = i;
    }
  }
  for (std::size_t i = 0; i < spec.signals.size(); ++i) {
    const auto& s = spec.signals[i];
    if (s.mux_value && !mux)
      problems.push_back({i, "signal '" + s.name + "' names a multiplexer value but the frame has no multiplexer signal"});
  }
  // Pairwise: frames carry a handful of signals, and the message must name both.
  for (std::size_t j = 0; j < spec.signals.size(); ++j) {
    const auto& b = spec.signals[j];
    if (!fits(b.field, spec.length)) continue;
    std::bitset<kMaxPayload * 8> bits_b;
    for_each_bit(b.field, [&](unsigned bit) { bits_b.set(bit); });
    for (std::size_t i = 0; i < j; ++i) {
      const auto& a = spec.signals[i];
      if (!fits(a.field, spec.length)) continue;
      if (a.mux_value && b.mux_value && *a.mux_value != *b.mux_value) continue;  // never both present
      std::optional<unsigned> shared;
      for_each_bit(a.field, [&](unsigned bit) {
        if (!shared && bits_b.test(bit)) shared = bit;
      });
      if (shared)
        problems.push_back({j, "signal '" + b.name + "' overlaps signal '" + a.name + "' at bit " +
                                   std::to_string(*shared) + "; signals of one frame must use distinct bits"});
    }
  }
  return problems;
}

FrameCodec::FrameCodec(FrameSpec spec) : spec_(std::move(spec)) {
  for (std::size_t i = 0; i < spec_.signals.size(); ++i)
    if (spec_.signals[i].is_multiplexer) mux_ = i;
}

bool FrameCodec::set(std::size_t index, double value) {
  const auto before = bytes_;
  const auto& s = spec_.signals[index];
  const std::span<std::uint8_t> p(bytes_.data(), spec_.length);
  if (s.mux_value && mux_) insert_raw(p, spec_.signals[*mux_].field, *s.mux_value);
  insert_raw(p, s.field, to_raw(value, s.field.length, s.scaling));
  return before != bytes_;
}

}  // namespace pb::can
