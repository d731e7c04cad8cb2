// Blocks as the lists in messages and in `eval` show them: what a user needs to pick one.
#include <algorithm>
#include <string>

#include "io/number_text.hpp"
#include "obj8/animation.hpp"
#include "obj8/motion.hpp"

namespace pb::obj8 {

namespace {

constexpr std::size_t kMaxDatarefsShown = 3;

std::string datarefs_text(const AnimModel& m, const DatarefTable& names, const Block& blk) {
  std::vector<DatarefId> ids;
  for (auto c : blk.commands) {
    const auto id = m.commands[c].dataref;
    if (id != kNoDataref && std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  }
  if (ids.empty()) return "reads no dataref";
  std::string s = "reads ";
  for (std::size_t i = 0; i < ids.size() && i < kMaxDatarefsShown; ++i) s += (i ? ", " : "") + names.name(ids[i]);
  if (ids.size() > kMaxDatarefsShown) s += " and " + std::to_string(ids.size() - kMaxDatarefsShown) + " more";
  return s;
}

std::string motion_text(const Motion& g, bool rotation) {
  return std::string(rotation ? "rotation about " : "translation along ") + axis_text(g.axis) + ": " +
         rounded_text(g.lo) + " to " + rounded_text(g.hi) + (rotation ? " degrees" : " metres") + " over keys " +
         rounded_text(g.key_lo) + " to " + rounded_text(g.key_hi);
}

}  // namespace

std::string describe_block(const AnimModel& m, const DatarefTable& names, BlockIndex b) {
  const Block& blk = m.blocks[b];
  std::string s = "line " + std::to_string(blk.line);
  if (!blk.name.empty()) s += " \"" + blk.name + "\"";
  s += ": " + datarefs_text(m, names, blk);
  bool moving = false;
  for (const auto& g : moving_rotations(m, b)) s += "; " + motion_text(g, true), moving = true;
  for (const auto& g : moving_translations(m, b)) s += "; " + motion_text(g, false), moving = true;
  if (!visibility_datarefs(m, b).empty()) s += "; shown or hidden", moving = true;
  if (!moving) s += "; nothing moves";
  return s;
}

std::string block_list(const AnimModel& m, const DatarefTable& names, const std::vector<BlockIndex>& blocks,
                       std::size_t max) {
  std::string s;
  for (std::size_t i = 0; i < blocks.size() && i < max; ++i) s += "\n  " + describe_block(m, names, blocks[i]);
  if (blocks.size() > max) s += "\n  and " + std::to_string(blocks.size() - max) + " more";
  return s;
}

void shift_lines(AnimModel& m, int delta) {
  for (auto& b : m.blocks) {
    b.line += delta;
    if (b.end_line) b.end_line += delta;
    for (auto& t : b.tris) t.line += delta;
  }
  for (auto& c : m.commands) c.line += delta;
}

}  // namespace pb::obj8
