// Which block a panel output binds to (`block:` in the panel config).
#include <string>

#include "obj8/animation.hpp"

namespace pb::obj8 {

namespace {
std::string list_lines(const AnimModel& m, const std::vector<BlockIndex>& bs) {
  std::string out;
  for (std::size_t i = 0; i < bs.size(); ++i) {
    if (i) out += ", ";
    out += "block " + std::to_string(bs[i]) + " (ANIM_begin at line " + std::to_string(m.blocks[bs[i]].line) + ")";
  }
  return out;
}

std::string all_blocks(const AnimModel& m) {
  if (m.blocks.empty()) return "the file has no ANIM_begin blocks";
  std::vector<BlockIndex> all;
  for (BlockIndex b = 0; b < m.blocks.size() && b < 20; ++b) all.push_back(b);
  return "blocks: " + list_lines(m, all) + (m.blocks.size() > 20 ? ", ..." : "");
}
}  // namespace

std::variant<BlockIndex, std::string> select_block(const AnimModel& model, const DatarefTable& names,
                                                  const BlockSelector& sel) {
  int set = sel.line.has_value() + sel.tris_offset.has_value() + sel.dataref.has_value();
  if (set != 1) return std::string("a block selector names exactly one of line, tris_offset, dataref");

  std::vector<BlockIndex> hits;
  std::string what;
  if (sel.line) {
    what = "no block begins (ANIM_begin) at line " + std::to_string(*sel.line);
    for (BlockIndex b = 0; b < model.blocks.size(); ++b)
      if (model.blocks[b].line == *sel.line) hits.push_back(b);
  } else if (sel.tris_offset) {
    what = "no block draws TRIS at offset " + std::to_string(*sel.tris_offset);
    for (BlockIndex b = 0; b < model.blocks.size(); ++b)
      for (const auto& t : model.blocks[b].tris)
        if (t.offset == *sel.tris_offset) {
          hits.push_back(b);
          break;
        }
  } else {
    what = "no block's own commands read dataref '" + *sel.dataref + "'";
    if (auto id = names.find(*sel.dataref)) {
      for (BlockIndex b = 0; b < model.blocks.size(); ++b)
        for (auto c : model.blocks[b].commands)
          if (model.commands[c].dataref == *id) {
            hits.push_back(b);
            break;
          }
    }
  }
  if (hits.size() == 1) return hits.front();
  if (hits.empty()) return what + "; " + all_blocks(model);
  std::string which = sel.line ? "line " + std::to_string(*sel.line)
                      : sel.tris_offset ? "TRIS offset " + std::to_string(*sel.tris_offset)
                                        : "dataref '" + *sel.dataref + "'";
  return which + " matches " + std::to_string(hits.size()) + " blocks: " + list_lines(model, hits) +
         "; select by line of ANIM_begin instead";
}

}  // namespace pb::obj8
