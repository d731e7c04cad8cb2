#pragma once
// Pure signal generators of sim input channels: value at time t (seconds since the run began).
#include <optional>

#include "drivers/sim/sim_settings.hpp"

namespace pb::sim {

double generate(const GeneratorSpec& g, double t);
// A generator whose value never changes needs no timer: the loop stays idle (CPU ~0).
bool is_static(const GeneratorSpec& g);
// When the value may next change after t: nullopt if never (no timer needed), the next step
// time for steps, just after the next edge for a square wave, one sample period later for the
// continuous kinds.
std::optional<double> next_change(const GeneratorSpec& g, double t, double device_rate_hz);
// Until when (exclusive) generate() and next_change() give at every moment from t on what they
// give at t: for ever for a static generator (and a ramp that has ended), the next step's time
// for steps, a microsecond before the next edge for a square wave (far beyond the rounding of
// t / period), and t itself for the kinds that change at the device rate. The sim device skips a
// quiet channel's generation and its next change until then (issue 28: a home cockpit's
// sixteen switches were most of its twin's work at every 1 kHz report).
double quiet_until(const GeneratorSpec& g, double t);
// Deterministic noise in [-1, 1] for (seed, n): the same run gives the same numbers.
double unit_noise(unsigned seed, unsigned long long n);

}  // namespace pb::sim
