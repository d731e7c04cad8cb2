#pragma once
// What evaluation reads, copied out of the model once and laid out for the loops of
// evaluator.cpp (the model stays the source of truth). Internal to core/obj8.
//
// Values are stored per kind: a rotation's angle is one double, a translation's offset a Vec3,
// a show/hide's match a byte. Each kind has its own programs, in file order, so each loop
// reads one array front to back and has no branch on the kind.
#include <cstdint>
#include <vector>

#include "obj8/animation.hpp"
#include "obj8/key_table.hpp"

namespace pb::obj8::detail {

// y + d*s for an angle (double) or an offset (Vec3).
inline double madd(double y, double s, double d) { return y + s * d; }
inline Vec3 madd(const Vec3& y, const Vec3& s, double d) { return {y.x + s.x * d, y.y + s.y * d, y.z + s.z * d}; }
inline bool same(double a, double b) { return a == b; }
inline bool same(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// One key of a table whose outputs are Y.
template <class Y>
struct Knot {
  double x;  // dataref value
  Y y;       // output there
};

// A rotation (Y = double, degrees) or translation (Y = Vec3) as a key table (R1-R4).
template <class Y>
struct Table {
  DatarefId ref;       // kNoDataref reads 0 (R5)
  std::uint32_t out;   // its value's slot
  std::uint32_t begin, count;  // knots
  double loop;         // R4; 0 = none
};

// R3 over knots [k, k + n): the segment, then linear interpolation in it (extrapolation along
// the end segments). n >= 1.
template <class Y>
Y interpolate(const Knot<Y>* k, std::uint32_t n, double v) {
  if (n == 1) return k[0].y;
  std::uint32_t i = 0;
  while (i + 2 < n && v >= k[i + 1].x) ++i;
  const Knot<Y>& a = k[i];
  const Knot<Y>& b = k[i + 1];
  double t = (v - a.x) / (b.x - a.x);
  if constexpr (std::is_same_v<Y, double>) {
    return a.y + (b.y - a.y) * t;
  } else {
    return {a.y.x + (b.y.x - a.y.x) * t, a.y.y + (b.y.y - a.y.y) * t, a.y.z + (b.y.z - a.y.z) * t};
  }
}

// R5: ids past the span (and kNoDataref, which is huge) read 0.
inline double read(std::span<const double> values, DatarefId ref) {
  return ref < values.size() ? values[ref] : 0.0;
}

template <class Y>
struct Programs {
  std::vector<Table<Y>> tables;
  std::vector<Knot<Y>> knots;

  Y compute(std::uint32_t i, std::span<const double> values) const {
    const Table<Y>& t = tables[i];
    return interpolate(knots.data() + t.begin, t.count, apply_loop(read(values, t.ref), t.loop));
  }
  void evaluate(std::span<const double> values, std::vector<Y>& out) const {
    for (std::uint32_t i = 0, n = static_cast<std::uint32_t>(tables.size()); i < n; ++i) out[tables[i].out] = compute(i, values);
  }
};

// ANIM_show / ANIM_hide (R7): matched when lo <= value <= hi, after the loop (R4).
struct Range {
  DatarefId ref;
  bool show;
  double lo, hi, loop;
  bool matches(std::span<const double> values) const {
    double v = apply_loop(read(values, ref), loop);
    return lo <= v && v <= hi;
  }
};

// Where a command's program and value live.
struct CommandSlot {
  CommandKind kind;
  std::uint32_t program;  // index into its kind's programs (angles, offsets, ranges)
  std::uint32_t slot;     // index into its kind's values
};

struct EvalTables {
  std::vector<CommandSlot> command;  // per command of the model
  Programs<double> angles;           // rotations
  Programs<Vec3> offsets;            // translations
  std::vector<Range> ranges;         // show/hide, slot = index
  std::uint32_t n_angles = 0, n_offsets = 0;

  explicit EvalTables(const AnimModel& model);
};

}  // namespace pb::obj8::detail
