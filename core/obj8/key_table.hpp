#pragma once
// Key tables (R1-R4): how a rotation or translation maps a dataref value to its output.
#include <cmath>
#include <span>
#include <vector>

#include "obj8/animation.hpp"

namespace pb::obj8 {

// R2: sort by input, ascending, stable; of keys with equal input the later one in the file
// (the later one in `keys`) replaces the earlier.
void sort_and_fold(std::vector<Key>& keys);

// Inline: these two are the whole per-command cost of evaluation (about a nanosecond).

// R4 for L > 0: v - L*floor(v/L), which lies in [0, L).
inline double wrap(double v, double loop) {
  double r = v - loop * std::floor(v / loop);
  return r >= loop ? 0.0 : r;  // rounding can land on L for tiny negative v; [0, L) is the promise
}

// R4: wrap(v, L) for L > 0; v itself for L == 0.
inline double apply_loop(double v, double loop) { return loop > 0 ? wrap(v, loop) : v; }

// R3: linear interpolation inside, linear extrapolation along the end segments outside,
// constant for one key. `keys` sorted and folded, not empty.
inline Vec3 interpolate(std::span<const Key> keys, double v) {
  if (keys.size() == 1) return keys[0].output;
  std::size_t i = 0;
  while (i + 2 < keys.size() && v >= keys[i + 1].input) ++i;
  const Key& a = keys[i];
  const Key& b = keys[i + 1];
  double t = (v - a.input) / (b.input - a.input);
  return {a.output.x + (b.output.x - a.output.x) * t, a.output.y + (b.output.y - a.output.y) * t,
          a.output.z + (b.output.z - a.output.z) * t};
}

}  // namespace pb::obj8
