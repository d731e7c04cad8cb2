#include "drivers/sim/sim_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace pb::sim {

double unit_noise(unsigned seed, unsigned long long n) {
  // splitmix64: good enough spread, no state, reproducible.
  unsigned long long z = n * 0x9E3779B97F4A7C15ull + seed * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) / static_cast<double>(1ull << 52) - 1.0;
}

namespace {
double raw_value(const GeneratorSpec& g, double t);
}  // namespace

double generate(const GeneratorSpec& g, double t) {
  const double v = raw_value(g, t);
  // A real sensor reports counts: a lever at rest, or moving slowly, repeats its value.
  return g.resolution > 0 ? std::round(v / g.resolution) * g.resolution : v;
}

namespace {
double raw_value(const GeneratorSpec& g, double t) {
  const double span = g.max - g.min;
  const double cycles = g.period > 0 ? t / g.period + g.phase : 0;
  switch (g.kind) {
    case GeneratorKind::none:
    case GeneratorKind::silent:
    case GeneratorKind::constant:
      return g.value;
    case GeneratorKind::steps: {
      double v = g.steps.empty() ? g.value : g.steps.front().second;
      for (const auto& [at, value] : g.steps)
        if (t >= at) v = value;
      return v;
    }
    case GeneratorKind::ramp: {
      double f = g.period > 0 ? t / g.period : 1;
      f = g.repeat ? f - std::floor(f) : std::fmin(f, 1.0);
      return g.min + span * f;
    }
    case GeneratorKind::sine:
      return g.min + span * 0.5 * (1 - std::cos(2 * std::numbers::pi * cycles));
    case GeneratorKind::square:
      return cycles - std::floor(cycles) < 0.5 ? g.min : g.max;
    case GeneratorKind::noise: {
      const double rate = g.rate_hz > 0 ? g.rate_hz : 100;
      const auto n = static_cast<unsigned long long>(std::max(0.0, t * rate));
      return g.min + span * 0.5 * (unit_noise(g.seed, n) + 1);
    }
  }
  return 0;
}
}  // namespace

bool is_static(const GeneratorSpec& g) {
  return g.kind == GeneratorKind::none || g.kind == GeneratorKind::silent || g.kind == GeneratorKind::constant ||
         (g.kind == GeneratorKind::steps && g.steps.size() <= 1) || g.max == g.min;
}

std::optional<double> next_change(const GeneratorSpec& g, double t, double device_rate_hz) {
  if (is_static(g)) return std::nullopt;
  if (g.kind == GeneratorKind::steps) {
    for (const auto& step : g.steps)
      if (step.first > t) return step.first;
    return std::nullopt;
  }
  if (g.kind == GeneratorKind::ramp && !g.repeat && g.period > 0 && t >= g.period) return std::nullopt;
  // A square wave changes only at its edges: a switch flipped every few seconds wakes the loop
  // then, as a real GPIO line's edge does, not at the device rate (issue 28: two such devices
  // were 200 of a home cockpit's wake-ups a second). A microsecond after the edge, so the
  // value computed there is the new one whatever the rounding of t / period.
  if (g.kind == GeneratorKind::square && g.period > 0) {
    const double half_cycles = std::floor(2 * (t / g.period + g.phase)) + 1;
    return std::max((half_cycles / 2 - g.phase) * g.period, t) + 1e-6;
  }
  const double rate = g.rate_hz > 0 ? g.rate_hz : device_rate_hz;
  return t + 1.0 / rate;
}

double quiet_until(const GeneratorSpec& g, double t) {
  // Static, an ended ramp (no change ahead: for ever) and steps (the next step) hold exactly
  // until their next change; a square wave until just before its edge.
  const bool holds = is_static(g) || g.kind == GeneratorKind::steps ||
                     (g.kind == GeneratorKind::ramp && !g.repeat && g.period > 0 && t >= g.period);
  if (holds) return next_change(g, t, 1).value_or(std::numeric_limits<double>::infinity());
  if (g.kind == GeneratorKind::square && g.period > 0) return std::max(t, *next_change(g, t, 1) - 2e-6);
  return t;
}

}  // namespace pb::sim
