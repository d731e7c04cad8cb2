#include "obj8/motion.hpp"

#include <algorithm>
#include <cmath>

#include "io/number_text.hpp"
#include "obj8/chain.hpp"

namespace pb::obj8 {

namespace {

// Axes closer than this to (anti)parallel are one axis (the same tolerance as R10's sum).
constexpr double kParallel = 1 - 1e-9;

double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 minus(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 scaled(const Vec3& a, double k) { return {a.x * k, a.y * k, a.z * k}; }

bool same_output(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// A translation's direction of travel: from its first key to the key farthest from it.
std::optional<Vec3> direction(const Command& c) {
  const Vec3& first = c.keys.front().output;
  Vec3 far{};
  double best = 0;
  for (const auto& k : c.keys)
    if (double d = norm(minus(k.output, first)); d > best) best = d, far = minus(k.output, first);
  if (best == 0) return std::nullopt;
  return scaled(far, 1 / best);
}

bool on_line(const Command& c, const Vec3& dir) {
  const Vec3& first = c.keys.front().output;
  for (const auto& k : c.keys) {
    const Vec3 d = minus(k.output, first);
    const double along = dot(d, dir);
    if (norm(minus(d, scaled(dir, along))) > 1e-9 * std::max(1.0, norm(d))) return false;
  }
  return true;
}

void add_to_groups(std::vector<Motion>& groups, const Vec3& axis, double lo, double hi, const Command& c,
                   bool straight) {
  // Keys are sorted by input (R2).
  const double key_lo = c.keys.front().input, key_hi = c.keys.back().input;
  for (auto& g : groups) {
    const double d = dot(g.axis, axis);
    if (d >= kParallel || d <= -kParallel) {
      // Antiparallel commands turn the other way: their range counts negated (R10).
      const double a = d > 0 ? lo : -hi, b = d > 0 ? hi : -lo;
      g.lo += a, g.hi += b;
      g.lines.push_back(c.line);
      g.straight = g.straight && straight;
      g.key_lo = std::min(g.key_lo, key_lo), g.key_hi = std::max(g.key_hi, key_hi);
      return;
    }
  }
  groups.push_back({axis, lo, hi, {c.line}, straight, key_lo, key_hi});
}

void sorted_unique(std::vector<DatarefId>& ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
}

}  // namespace

bool moves(const Command& c) {
  if (c.dataref == kNoDataref) return false;  // reads 0 for ever (R5): a constant
  if (c.kind == CommandKind::show || c.kind == CommandKind::hide) return true;
  for (const auto& k : c.keys)
    if (!same_output(k.output, c.keys.front().output)) return true;
  return false;
}

std::vector<Motion> moving_rotations(const AnimModel& m, BlockIndex b) {
  std::vector<Motion> groups;
  detail::for_chain_commands(m, b, [&](std::uint32_t i) {
    const Command& c = m.commands[i];
    if (c.kind != CommandKind::rotate || !moves(c)) return;
    double lo = c.keys.front().output.x, hi = lo;
    for (const auto& k : c.keys) lo = std::min(lo, k.output.x), hi = std::max(hi, k.output.x);
    add_to_groups(groups, c.axis, lo, hi, c, true);
  });
  return groups;
}

std::vector<Motion> moving_translations(const AnimModel& m, BlockIndex b) {
  std::vector<Motion> groups;
  detail::for_chain_commands(m, b, [&](std::uint32_t i) {
    const Command& c = m.commands[i];
    if (c.kind != CommandKind::translate || !moves(c)) return;
    const auto dir = direction(c);
    if (!dir) return;
    double lo = dot(c.keys.front().output, *dir), hi = lo;
    for (const auto& k : c.keys) {
      const double along = dot(k.output, *dir);
      lo = std::min(lo, along), hi = std::max(hi, along);
    }
    add_to_groups(groups, *dir, lo, hi, c, on_line(c, *dir));
  });
  return groups;
}

std::optional<Vec3> moving_rotation_axis(const AnimModel& m, BlockIndex b) {
  auto g = moving_rotations(m, b);
  if (g.size() != 1) return std::nullopt;
  return g.front().axis;
}

std::optional<Vec3> moving_translation_axis(const AnimModel& m, BlockIndex b) {
  auto g = moving_translations(m, b);
  if (g.size() != 1 || !g.front().straight) return std::nullopt;
  return g.front().axis;
}

std::vector<DatarefId> rotation_datarefs(const AnimModel& m, BlockIndex b, Vec3 axis) {
  std::vector<DatarefId> out;
  const double n = norm(axis);
  if (n == 0) return out;
  axis = scaled(axis, 1 / n);
  detail::for_chain_commands(m, b, [&](std::uint32_t i) {
    const Command& c = m.commands[i];
    const double d = dot(c.axis, axis);
    if (c.kind == CommandKind::rotate && moves(c) && (d >= kParallel || d <= -kParallel)) out.push_back(c.dataref);
  });
  sorted_unique(out);
  return out;
}

std::vector<DatarefId> frame_datarefs(const AnimModel& m, BlockIndex b) {
  std::vector<DatarefId> out;
  detail::for_chain_commands(m, b, [&](std::uint32_t i) {
    const Command& c = m.commands[i];
    if ((c.kind == CommandKind::rotate || c.kind == CommandKind::translate) && moves(c)) out.push_back(c.dataref);
  });
  sorted_unique(out);
  return out;
}

std::vector<DatarefId> visibility_datarefs(const AnimModel& m, BlockIndex b) {
  std::vector<DatarefId> out;
  detail::for_chain_commands(m, b, [&](std::uint32_t i) {
    const Command& c = m.commands[i];
    if ((c.kind == CommandKind::show || c.kind == CommandKind::hide) && moves(c)) out.push_back(c.dataref);
  });
  sorted_unique(out);
  return out;
}

std::string axis_text(Vec3 a) {
  return "[" + rounded_text(a.x) + ", " + rounded_text(a.y) + ", " + rounded_text(a.z) + "]";
}

}  // namespace pb::obj8
