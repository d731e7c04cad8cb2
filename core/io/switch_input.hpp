#pragma once
// Buttons and switches: one or more input channels in, one dataref value out.
//
// Modes (YAML `mode`):
//   momentary  one channel: value = on while pressed, off otherwise (a push button).
//   toggle     one channel: each press edge (released -> pressed) flips the value between
//              off and on (a push-on/push-off button). set_value() keeps it in step when the
//              sim changes the dataref, so the next press flips from the sim's value.
//   multi      one channel per position (a rotary selector): channel i active -> positions[i];
//              when several are active (make-before-break contacts) the most recently
//              activated wins; none active -> `default`.
//   analog     one analogue channel to a switch with hysteresis: on once raw rises above
//              hysteresis[1], off once it falls below hysteresis[0], unchanged in between
//              (a pot used as a gear lever without chatter at the threshold).
//
// Parameters (YAML key = field name):
//   on, off     dataref values, default 1 and 0 (momentary, toggle, analog).
//   positions   dataref value per channel (multi), at least 1.
//   default     dataref value when no position is active (multi), default 0.
//                 (field `default_value`: `default` is a C++ keyword)
//   hysteresis  [lo, hi] in raw units, lo <= hi (analog).
//   invert      bool, default false: a digital channel is active when its raw is 0 (buttons
//               wired to ground with pull-ups).
// A digital channel is active when raw != 0 (after invert). Debounce is the driver's job.
//
// Lifecycle: before the first sample every channel counts as released (so a toggle pressed
// at connect flips once) and value() is the mode's idle value (off, or default). The driver
// reports each channel's state on (re)connect; on_channel() then reports the value so the sim
// matches the panel. No allocation per sample.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace pb {

enum class SwitchMode { momentary, toggle, multi, analog };

struct SwitchParams {
  SwitchMode mode = SwitchMode::momentary;
  double on = 1.0;
  double off = 0.0;
  std::vector<double> positions;
  double default_value = 0.0;
  std::array<double, 2> hysteresis{0.4, 0.6};
  bool invert = false;
};

class SwitchInput {
 public:
  static std::optional<std::string> validate(const SwitchParams& p);
  explicit SwitchInput(SwitchParams p);

  // How many channels this switch reads (multi: positions.size(); others: 1).
  std::size_t channels() const;

  // A sample of channel `index` at time t. Returns the new dataref value when it changed,
  // or on the first sample (state report), else nullopt. Out-of-range index: ignored.
  std::optional<double> on_channel(std::size_t index, double raw, double t);

  // The sim changed the dataref (toggle: the next press flips from v; others: remembered
  // until the next sample sets the value from the hardware again).
  void set_value(double v) { value_ = v; }

  double value() const { return value_; }
  // For the monitor: whether channel `index` is active now.
  bool active(std::size_t index) const;

 private:
  double compute() const;

  SwitchParams p_;
  std::vector<unsigned char> active_;   // per channel
  std::vector<std::size_t> order_;      // multi: activation stamp per channel (0 = inactive)
  std::size_t stamp_ = 0;
  double value_ = 0.0;
  bool reported_once_ = false;
};

}  // namespace pb
