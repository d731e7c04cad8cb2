// Which block a panel output binds to (`block:` in the panel config).
#include <algorithm>
#include <string>

#include "diag/suggest.hpp"
#include "obj8/animation.hpp"

namespace pb::obj8 {

namespace {

std::vector<BlockIndex> all_blocks(const AnimModel& m) {
  std::vector<BlockIndex> all(m.blocks.size());
  for (BlockIndex b = 0; b < m.blocks.size(); ++b) all[b] = b;
  return all;
}

std::string blocks_text(const AnimModel& m, const DatarefTable& names) {
  if (m.blocks.empty()) return "the file has no ANIM_begin blocks";
  return "its blocks:" + block_list(m, names, all_blocks(m));
}

// The innermost block whose ANIM_begin..ANIM_end holds `line`.
std::optional<BlockIndex> block_holding(const AnimModel& m, int line) {
  std::optional<BlockIndex> best;
  for (BlockIndex b = 0; b < m.blocks.size(); ++b)
    if (m.blocks[b].line < line && line <= m.blocks[b].end_line) best = b;  // later = deeper
  return best;
}

std::string block_name_text(const AnimModel& m, BlockIndex b) {
  const auto& blk = m.blocks[b];
  std::string s = "the block";
  if (!blk.name.empty()) s += " \"" + blk.name + "\"";
  return s + " of line " + std::to_string(blk.line);
}

std::vector<std::string> every_name(const AnimModel& m) {
  std::vector<std::string> out;
  for (const auto& b : m.blocks) {
    if (!b.name.empty()) out.push_back(b.name);
    for (const auto& o : b.objects) out.push_back(o);
  }
  return out;
}

std::vector<std::string> every_dataref(const AnimModel& m, const DatarefTable& names) {
  std::vector<std::string> out;
  for (const auto& c : m.commands)
    if (c.dataref != kNoDataref) {
      const auto& n = names.name(c.dataref);
      if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
    }
  return out;
}

}  // namespace

std::variant<BlockIndex, std::string> select_block(const AnimModel& model, const DatarefTable& names,
                                                  const BlockSelector& sel) {
  int set = sel.line.has_value() + sel.tris_offset.has_value() + sel.dataref.has_value() + sel.name.has_value();
  if (set != 1) return std::string("a block selector names exactly one of name, line, tris_offset, dataref");

  std::vector<BlockIndex> hits;
  std::string what;
  if (sel.line) {
    what = "no block begins (ANIM_begin) at line " + std::to_string(*sel.line);
    for (BlockIndex b = 0; b < model.blocks.size(); ++b)
      if (model.blocks[b].line == *sel.line) hits.push_back(b);
    if (hits.empty())
      if (auto in = block_holding(model, *sel.line)) {
        const auto& blk = model.blocks[*in];
        std::string msg = what + "; line " + std::to_string(*sel.line) + " is inside " + block_name_text(model, *in) +
                          ": write line: " + std::to_string(blk.line);
        if (!blk.name.empty()) msg += " (or name: \"" + blk.name + "\")";
        return msg;
      }
  } else if (sel.tris_offset) {
    what = "no block draws TRIS at offset " + std::to_string(*sel.tris_offset);
    for (BlockIndex b = 0; b < model.blocks.size(); ++b)
      for (const auto& t : model.blocks[b].tris)
        if (t.offset == *sel.tris_offset) {
          hits.push_back(b);
          break;
        }
  } else if (sel.name) {
    // The block's own name first; else the block that draws an object of that name.
    for (BlockIndex b = 0; b < model.blocks.size(); ++b)
      if (model.blocks[b].name == *sel.name) hits.push_back(b);
    if (hits.empty())
      for (BlockIndex b = 0; b < model.blocks.size(); ++b) {
        const auto& o = model.blocks[b].objects;
        if (std::find(o.begin(), o.end(), *sel.name) != o.end()) hits.push_back(b);
      }
    const auto known = every_name(model);
    what = "no block or object is named \"" + *sel.name + "\"";
    if (auto c = closest(*sel.name, known); !c.empty()) what += " (did you mean \"" + c + "\"?)";
    else if (known.empty()) what += " (the file has no exporter names: select by line, tris or dataref)";
  } else {
    what = "no block's own commands read dataref '" + *sel.dataref + "'" +
           did_you_mean(*sel.dataref, every_dataref(model, names));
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
  if (hits.empty()) return what + "; " + blocks_text(model, names);
  std::string which = sel.line          ? "line " + std::to_string(*sel.line)
                      : sel.tris_offset ? "TRIS offset " + std::to_string(*sel.tris_offset)
                      : sel.name        ? "name \"" + *sel.name + "\""
                                        : "dataref '" + *sel.dataref + "'";
  return which + " matches " + std::to_string(hits.size()) + " blocks; select one by line: (of its ANIM_begin):" +
         block_list(model, names, hits);
}

}  // namespace pb::obj8
