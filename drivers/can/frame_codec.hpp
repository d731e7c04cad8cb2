#pragma once
// The signals of one CAN frame: validation (overlaps, bits past the frame), decoding a received
// payload into physical values and encoding outputs into the frame's bytes. Pure: no I/O.
//
// Multiplexing (DBC "M" / "mN"): one signal may be the frame's multiplexer; a signal with
// `mux_value` is present only when the multiplexer reads that value. Encoding a multiplexed
// signal also writes its multiplexer value, since the receiver could not tell the page apart
// otherwise.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "drivers/can/signal_codec.hpp"

namespace pb::can {

struct CanId {
  std::uint32_t id = 0;
  bool extended = false;  // 29-bit identifier
  bool operator==(const CanId&) const = default;
};

struct SignalSpec {
  std::string name;
  BitField field;
  Scaling scaling;
  bool is_multiplexer = false;
  std::optional<std::uint64_t> mux_value;  // present only on this multiplexer page
};

inline constexpr std::size_t kMaxPayload = 64;  // CAN FD

struct FrameSpec {
  CanId id;
  std::size_t length = 8;  // payload bytes the frame must carry
  std::vector<SignalSpec> signals;
};

// Problems with a frame's layout, one text per problem naming the signals (empty: valid).
// Two signals overlap when they share a bit and could be present at once (same or no page).
struct LayoutProblem {
  std::size_t signal;  // index into FrameSpec::signals of the offending (later) signal
  std::string message;
};
std::vector<LayoutProblem> check_layout(const FrameSpec& spec);

class FrameCodec {
 public:
  explicit FrameCodec(FrameSpec spec);

  const FrameSpec& spec() const { return spec_; }

  // Decodes `payload` (length checked by the caller). Calls out(index, value) for every signal
  // present on the frame's multiplexer page (every signal when there is no multiplexer).
  template <class Out>
  void decode(std::span<const std::uint8_t> payload, Out&& out) const {
    std::optional<std::uint64_t> page;
    if (mux_) page = extract_raw(payload, spec_.signals[*mux_].field);
    for (std::size_t i = 0; i < spec_.signals.size(); ++i) {
      const auto& s = spec_.signals[i];
      if (s.mux_value && s.mux_value != page) continue;
      out(i, to_physical(extract_raw(payload, s.field), s.field.length, s.scaling));
    }
  }

  // Sets signal `index` to `value` in the frame's bytes; every other signal keeps the value
  // it was last set to (zero bits before any). Returns true if the bytes changed.
  bool set(std::size_t index, double value);
  std::span<const std::uint8_t> bytes() const { return {bytes_.data(), spec_.length}; }
  // Every bit back to zero (before composing one multiplexer page from its signals).
  void clear() { bytes_.fill(0); }

 private:
  FrameSpec spec_;
  std::optional<std::size_t> mux_;
  std::array<std::uint8_t, kMaxPayload> bytes_{};
};

}  // namespace pb::can
