#pragma once
// The pieces a PanelRuntime is wired from (internal to the daemon).
#include <optional>

#include "daemon/panel_runtime.hpp"
#include "io/threshold.hpp"

namespace pb::daemon {

inline constexpr std::uint32_t kNone = 0xFFFFFFFFu;

struct PanelRuntime::Device final : drivers::DriverEvents {
  struct Route {
    std::uint32_t input = kNone;  // index into inputs_
    std::uint32_t role = 0;       // multi: position; encoder: 0 a, 1 b, 2 up, 3 down
  };
  PanelRuntime* runtime = nullptr;
  std::string name;
  std::unique_ptr<drivers::Driver> driver;
  drivers::DeviceState state = drivers::DeviceState::offline;
  std::string reason;
  bool reported = false;  // the driver has reported a state at least once
  std::vector<std::vector<Route>> routes;  // per bound input channel
  std::vector<std::string> input_names;    // per bound input channel
  std::vector<double> raw;                 // last raw value per bound input channel

  void on_sample(drivers::ChannelId ch, double value, drivers::Clock::time_point t) override {
    runtime->on_sample(*this, ch, value, t);
  }
  void on_stale(drivers::ChannelId ch) override { runtime->on_stale(*this, ch); }
  void on_state(drivers::DeviceState s, std::string_view why) override { runtime->on_device_state(*this, s, why); }
};

struct PanelRuntime::Input {
  const config::InputSpec* spec = nullptr;
  std::string label;
  DatarefId dataref = kNoDataref;
  std::optional<AxisInput> axis;
  std::optional<SwitchInput> toggle_or_switch;
  std::optional<EncoderInput> encoder;
  std::vector<char> pressed;  // per role, for edge detection (encoder buttons, commands)
  double raw = 0;
  double value = 0;
  bool stale = false;  // its channel reported no fresh value; cleared by the next sample
  // Toggles and encoders follow the sim (a click in the 3-D cockpit moves the same dataref).
  bool follows_sim = false;
  // The last value sent to the sim and when: until the sim echoes it (or the grace time
  // passes) the sim's older value still in flight is not taken for a change.
  std::optional<double> sent;
  double sent_at = 0;
};

struct PanelRuntime::Animation {
  const config::AnimationSpec* spec = nullptr;
  obj8::BlockIndex base = 0;  // where its block 0 stands in the panel's combined model
  obj8::BlockIndex block() const { return base + spec->block; }  // the selected block, combined
};

struct PanelRuntime::Output {
  const config::OutputSpec* spec = nullptr;
  std::string label;
  OutputChain chain;
  std::uint32_t animation = kNone;
  obj8::BlockIndex block = obj8::kNoBlock;  // in the combined model
  obj8::Vec3 axis;
  DatarefId dataref = kNoDataref;
  std::uint32_t device = kNone;
  drivers::ChannelId channel = 0;
  std::vector<std::uint32_t> source_devices;  // devices whose inputs feed it
  std::vector<std::uint32_t> source_inputs;   // inputs that write what it reads
  bool sim_dependent = false;                 // reads a dataref that comes from the sim
  double from_value = 0;
  std::optional<Threshold> threshold;         // a lamp lit above (or below) a level
  bool released = false;                      // release() sent since the last write
  std::optional<double> release_at;           // parked and still: when release() is due
  explicit Output(OutputParams p) : chain(std::move(p)) {}
};

}  // namespace pb::daemon
