#pragma once
// Typed settings of a `driver: sim` device (see parse_sim_settings for the YAML keys).
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config/yaml_reader.hpp"

namespace pb::sim {

// none: reports its value (0 until injected or replayed) at start and after a dropout, as a
// device reports its state when it appears; silent: reports only what is injected or replayed,
// never on its own (a USB joystick at rest that sends nothing until it is moved).
enum class GeneratorKind { none, silent, constant, steps, ramp, sine, square, noise };

struct GeneratorSpec {
  GeneratorKind kind = GeneratorKind::none;
  double value = 0;                              // constant
  double min = 0, max = 1;                       // sine, square, noise range; ramp from/to
  double period = 1;                             // sine, square (s); ramp duration (s)
  double phase = 0;                              // fraction of a period, 0..1
  bool repeat = true;                            // ramp: saw-tooth when true, else holds at max
  std::vector<std::pair<double, double>> steps;  // [t, value], t increasing
  unsigned seed = 1;                             // noise
  double rate_hz = 0;                            // sample rate override (0: the device's)
  double resolution = 0;                         // values rounded to this step (an ADC's count); 0: none
};

enum class FaultKind { dropout, stuck, noise, latency };

struct FaultSpec {
  FaultKind kind = FaultKind::dropout;
  double at = 0, duration = 0;  // seconds from the start of the run
  std::string channel;          // stuck/noise: empty = every channel
  double amount = 0;            // noise amplitude; latency seconds
};

struct SimSettings {
  std::map<std::string, GeneratorSpec> inputs;  // input channels (declared)
  std::vector<std::string> outputs;             // declared outputs; empty: any name is accepted
  double rate_hz = 100;                         // generator sample rate
  std::chrono::milliseconds read_every{0};      // read_every_ms, as a HID device's; 0: each sample at once (YAML default: config::kReadEveryDefault)
  std::optional<std::string> replay;            // JSON lines {"t":S,"channel":C,"value":V}
  std::optional<std::string> record;            // JSON lines of output writes
  std::vector<FaultSpec> faults;
};

// The keys of a `driver: sim` device (config/section_keys.hpp).
const config::KeyTable& sim_keys();

// Reads the device's mapping (driver: sim already chosen). Paths are relative to the panel file.
std::optional<SimSettings> parse_sim_settings(config::MapReader& device);

}  // namespace pb::sim
