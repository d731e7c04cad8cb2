#include "obj8/eval_tables.hpp"

#include <algorithm>

namespace pb::obj8::detail {

namespace {

constexpr std::uint32_t kNone = 0xFFFFFFFFu;

bool is_showhide(CommandKind k) { return k == CommandKind::show || k == CommandKind::hide; }

// Adds c's program to p in the form its table takes, and returns {form, program index}. Every
// value starts in start[slot]; a constant's stays there: one key (R3: its one output for every
// input) or no dataref (R5: it reads 0 for ever).
template <class Y>
std::pair<Form, std::uint32_t> add(Programs<Y>& p, const Command& c, std::uint32_t slot, std::vector<Y>& start) {
  const auto& k = c.keys;
  start.push_back(value_at<Y>(k, apply_loop(0.0, c.loop)));
  if (k.size() == 1 || c.dataref == kNoDataref) return {Form::constant, 0};
  if (k.size() == 2 && !(c.loop > 0)) {
    p.linear.push_back({c.dataref, slot, segment_between<Y>(k[0], k[1])});
    return {Form::linear, static_cast<std::uint32_t>(p.linear.size() - 1)};
  }
  auto& list = c.loop > 0 ? p.looped : p.tables;
  list.push_back({c.dataref, slot, static_cast<std::uint32_t>(p.segments.size()), static_cast<std::uint32_t>(k.size() - 1),
                  c.loop > 0 ? c.loop : 0.0});
  for (std::size_t i = 0; i + 1 < k.size(); ++i) p.segments.push_back(segment_between<Y>(k[i], k[i + 1]));
  return {c.loop > 0 ? Form::looped : Form::table, static_cast<std::uint32_t>(list.size() - 1)};
}

}  // namespace

EvalTables::EvalTables(const AnimModel& model) {
  const auto& cmds = model.commands;
  command.resize(cmds.size());
  for (std::size_t i = 0; i < cmds.size(); ++i) {
    const Command& c = cmds[i];
    if (c.kind == CommandKind::rotate) {
      auto slot = static_cast<std::uint32_t>(angle_at_start.size());
      auto [form, program] = add(angles, c, slot, angle_at_start);
      command[i] = {c.kind, form, program, slot};
    } else if (c.kind == CommandKind::translate) {
      auto slot = static_cast<std::uint32_t>(offset_at_start.size());
      auto [form, program] = add(offsets, c, slot, offset_at_start);
      command[i] = {c.kind, form, program, slot};
    } else {
      command[i] = {c.kind, Form::constant, kNone, kNone};  // its range slot: below, by block
    }
  }

  // R7: each block's own show/hides get contiguous ranges; its flag starts from its parent's.
  // A flag is dynamic when some show/hide before it on its chain reads a dataref.
  const auto& bl = model.blocks;
  blocks = static_cast<std::uint32_t>(bl.size());
  vis.resize(bl.size());
  std::vector<std::uint8_t> start_dynamic(bl.size(), 0), dynamic_after;  // per block, per range
  for (std::size_t b = 0; b < bl.size(); ++b) {
    VisBlock& v = vis[b];
    v.start_from = kNone;  // top level: flag_shown(), set below once every range is known
    if (BlockIndex p = bl[b].parent; p != kNoBlock) {
      const auto& pc = bl[p].commands;
      std::uint32_t src = kNone;  // the parent's last show/hide before this block began
      for (std::uint32_t i = bl[b].parent_commands_before; i > 0 && src == kNone; --i)
        if (is_showhide(cmds[pc[i - 1]].kind)) src = pc[i - 1];
      v.start_from = src == kNone ? p : flag_after(command[src].slot);
      start_dynamic[b] = src == kNone ? start_dynamic[p] : dynamic_after[command[src].slot];
    }
    bool dynamic = start_dynamic[b] != 0;
    v.begin = static_cast<std::uint32_t>(ranges.size());
    for (auto c : bl[b].commands) {
      const Command& k = cmds[c];
      if (!is_showhide(k.kind)) continue;
      command[c].slot = command[c].program = static_cast<std::uint32_t>(ranges.size());
      ranges.push_back({k.dataref, k.kind == CommandKind::show, k.show_lo, k.show_hi, k.loop});
      dynamic = dynamic || k.dataref != kNoDataref;
      dynamic_after.push_back(dynamic ? 1 : 0);
    }
    v.end = static_cast<std::uint32_t>(ranges.size());
    v.dynamic = dynamic;
    if (dynamic) vis_dynamic.push_back(static_cast<BlockIndex>(b));
  }
  for (std::size_t i = 0; i < cmds.size(); ++i)  // a show/hide in no block (the parser allows none): a slot all the same
    if (is_showhide(cmds[i].kind) && command[i].slot == kNone) {
      command[i].slot = command[i].program = static_cast<std::uint32_t>(ranges.size());
      ranges.push_back({cmds[i].dataref, cmds[i].kind == CommandKind::show, cmds[i].show_lo, cmds[i].show_hi, cmds[i].loop});
    }
  for (VisBlock& v : vis)
    if (v.start_from == kNone) v.start_from = flag_shown();

  // Descendants follow their block in file order, so a subtree is one index range.
  subtree_end.resize(bl.size());
  for (std::size_t b = 0; b < bl.size(); ++b) subtree_end[b] = static_cast<std::uint32_t>(b + 1);
  for (std::size_t b = bl.size(); b-- > 0;)
    if (BlockIndex p = bl[b].parent; p != kNoBlock) subtree_end[p] = std::max(subtree_end[p], subtree_end[b]);

  own_begin.assign(bl.size() + 1, 0);
  frame_from.assign(bl.size(), kNone);
  for (std::size_t b = 0; b < bl.size(); ++b) {
    own.insert(own.end(), bl[b].commands.begin(), bl[b].commands.end());
    own_begin[b + 1] = static_cast<std::uint32_t>(own.size());
    if (BlockIndex p = bl[b].parent; p != kNoBlock) {
      std::uint32_t k = bl[b].parent_commands_before;
      frame_from[b] = k == 0 ? start_mark(p) : bl[p].commands[k - 1];
    }
  }

  // dataref -> blocks whose own commands read it (each block once per dataref).
  for (const auto& c : cmds)
    if (c.dataref != kNoDataref) ids = std::max(ids, static_cast<std::size_t>(c.dataref) + 1);
  std::vector<std::vector<BlockIndex>> by_id(ids);
  for (std::size_t b = 0; b < bl.size(); ++b)
    for (auto c : bl[b].commands)
      if (DatarefId id = cmds[c].dataref; id != kNoDataref && (by_id[id].empty() || by_id[id].back() != b))
        by_id[id].push_back(static_cast<BlockIndex>(b));
  reader_begin.assign(ids + 1, 0);
  for (std::size_t id = 0; id < ids; ++id) {
    readers.insert(readers.end(), by_id[id].begin(), by_id[id].end());
    reader_begin[id + 1] = static_cast<std::uint32_t>(readers.size());
  }
}

}  // namespace pb::obj8::detail
