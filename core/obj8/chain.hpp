#pragma once
// A block's chain (R8, R10): its own commands, then for each ancestor the commands that stood
// before the point where the child began. Internal to core/obj8.
#include "obj8/animation.hpp"

namespace pb::obj8::detail {

// Calls f(block, count) for each link of b's chain, b first; f returns false to stop.
template <class F>
void for_chain(const AnimModel& m, BlockIndex b, F&& f) {
  if (b >= m.blocks.size()) return;
  auto count = static_cast<std::uint32_t>(m.blocks[b].commands.size());
  while (b != kNoBlock) {
    if (!f(b, count)) return;
    count = m.blocks[b].parent_commands_before;
    b = m.blocks[b].parent;
  }
}

// Calls f(command index) for every command on b's chain, b's own first (in file order).
template <class F>
void for_chain_commands(const AnimModel& m, BlockIndex b, F&& f) {
  for_chain(m, b, [&](BlockIndex blk, std::uint32_t count) {
    const auto& own = m.blocks[blk].commands;
    for (std::uint32_t i = 0; i < count; ++i) f(own[i]);
    return true;
  });
}

}  // namespace pb::obj8::detail
