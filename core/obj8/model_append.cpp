#include "obj8/animation.hpp"

namespace pb::obj8 {

BlockIndex append_model(AnimModel& into, const AnimModel& part) {
  const auto block_base = static_cast<BlockIndex>(into.blocks.size());
  const auto command_base = static_cast<std::uint32_t>(into.commands.size());
  into.commands.insert(into.commands.end(), part.commands.begin(), part.commands.end());
  for (Block b : part.blocks) {
    if (b.parent != kNoBlock) b.parent += block_base;
    for (auto& c : b.commands) c += command_base;
    into.blocks.push_back(std::move(b));
  }
  return block_base;
}

}  // namespace pb::obj8
