#pragma once
// What moves in a block, and what its values depend on.
//
// Real exporters (XPlane2Blender) write a key table per axis, and often one is constant: a
// gauge face tilted 74.3 degrees about X at every key, then the needle's rotation about Y. The
// constant one belongs to the frame; an output bound to `NAME.rotation` wants the one that
// moves. A command moves when its key table gives different outputs for different inputs.
//
// Dependencies: an output shows park until the datarefs its value is computed from are fresh,
// so each value lists exactly those (a needle does not wait for a dataref that only hides it).
#include <optional>
#include <vector>

#include "obj8/animation.hpp"

namespace pb::obj8 {

// The command's value varies with its dataref (rotate/translate with keys that differ). Show
// and hide always count as moving when they read a dataref.
bool moves(const Command& c);

// Rotations (or translations) on b's chain that move, grouped by axis: commands whose axes are
// parallel or antiparallel are one group (R10 sums them), listed in chain order.
struct Motion {
  Vec3 axis;                  // the group's axis (its first command's; a translation's direction)
  double lo = 0, hi = 0;      // the range its keys cover: degrees (rotation) or metres (translation)
  std::vector<int> lines;     // the lines of its commands
  bool straight = true;       // translation only: every key lies on one line through the first
  double key_lo = 0, key_hi = 0;  // the dataref values its keys span (of all its commands)
};
std::vector<Motion> moving_rotations(const AnimModel& m, BlockIndex b);
std::vector<Motion> moving_translations(const AnimModel& m, BlockIndex b);
// The one moving axis, when exactly one group moves.
std::optional<Vec3> moving_rotation_axis(const AnimModel& m, BlockIndex b);
std::optional<Vec3> moving_translation_axis(const AnimModel& m, BlockIndex b);

// The datarefs each kind of value of b is computed from (moving commands only), sorted, once each.
std::vector<DatarefId> rotation_datarefs(const AnimModel& m, BlockIndex b, Vec3 axis);
std::vector<DatarefId> frame_datarefs(const AnimModel& m, BlockIndex b);  // translation_along()
std::vector<DatarefId> visibility_datarefs(const AnimModel& m, BlockIndex b);

// "[0, 1, 0]" with up to 4 decimals, as a user writes it after `about`.
std::string axis_text(Vec3 axis);

}  // namespace pb::obj8
