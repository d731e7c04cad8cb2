// Evaluation (R3-R9): command values always (a key lookup and a lerp each), visibility per
// block, frames never here (see evaluator_queries.cpp: only when someone asks).
#include <algorithm>
#include <stdexcept>
#include <string>

#include "obj8/animation.hpp"
#include "obj8/eval_tables.hpp"

namespace pb::obj8 {

namespace {
constexpr std::uint32_t kNone = 0xFFFFFFFFu;
bool is_showhide(CommandKind k) { return k == CommandKind::show || k == CommandKind::hide; }
// Stores v in slot; true if that changed it (NaN always counts as a change).
template <class Y>
bool update(Y& slot, const Y& v) {
  bool changed = !detail::same(slot, v);
  slot = v;
  return changed;
}
}  // namespace

Evaluator::Evaluator(const AnimModel& model) : model_(&model), tables_(std::make_shared<detail::EvalTables>(model)) {
  const auto& cmds = model.commands;
  const auto& blocks = model.blocks;
  DatarefId max_id = 0;
  bool any_ref = false;
  for (const auto& c : cmds)
    if (c.dataref != kNoDataref) {
      max_id = std::max(max_id, c.dataref);
      any_ref = true;
    }
  angle_.assign(tables_->n_angles, 0.0);
  offset_.assign(tables_->n_offsets, Vec3{});
  matched_.assign(tables_->ranges.size(), 0);
  vis_after_.assign(cmds.size(), 1);
  cum_changed_.assign(cmds.size(), 0);

  std::size_t nb = blocks.size();
  start_vis_.assign(nb, 1);
  vis_.assign(nb, 1);
  start_changed_.assign(nb, 0);
  vis_source_.assign(nb, kNone);
  subtree_end_.resize(nb);
  showhide_begin_.assign(nb + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    subtree_end_[b] = static_cast<std::uint32_t>(b + 1);
    for (auto c : blocks[b].commands)
      if (is_showhide(cmds[c].kind)) showhide_.push_back(c);
    showhide_begin_[b + 1] = static_cast<std::uint32_t>(showhide_.size());
    if (BlockIndex p = blocks[b].parent; p != kNoBlock) {
      const auto& pc = blocks[p].commands;
      for (std::uint32_t i = blocks[b].parent_commands_before; i > 0; --i)
        if (is_showhide(cmds[pc[i - 1]].kind)) {
          vis_source_[b] = pc[i - 1];
          break;
        }
    }
  }
  // Descendants follow their block in file order, so a subtree is one index range.
  for (std::size_t b = nb; b-- > 0;)
    if (BlockIndex p = blocks[b].parent; p != kNoBlock) subtree_end_[p] = std::max(subtree_end_[p], subtree_end_[b]);

  // dataref -> blocks whose own commands read it (each block once per dataref).
  std::size_t nids = any_ref ? static_cast<std::size_t>(max_id) + 1 : 0;
  std::vector<std::vector<BlockIndex>> by_id(nids);
  for (std::size_t b = 0; b < nb; ++b)
    for (auto c : blocks[b].commands)
      if (DatarefId id = cmds[c].dataref; id != kNoDataref && (by_id[id].empty() || by_id[id].back() != b))
        by_id[id].push_back(static_cast<BlockIndex>(b));
  reader_begin_.assign(nids + 1, 0);
  for (std::size_t id = 0; id < nids; ++id) {
    readers_.insert(readers_.end(), by_id[id].begin(), by_id[id].end());
    reader_begin_[id + 1] = static_cast<std::uint32_t>(readers_.size());
  }

  seeds_.reserve(nb);
  changed_.reserve(nb);
  seed_epoch_.assign(nb, 0);
  evaluate_all({});
}

Vec3 Evaluator::value(std::uint32_t c) const {
  const detail::CommandSlot& k = tables_->command[c];
  switch (k.kind) {
    case CommandKind::rotate: return {angle_[k.slot], 0, 0};
    case CommandKind::translate: return offset_[k.slot];
    default: return {matched_[k.slot] ? 1.0 : 0.0, 0, 0};
  }
}

bool Evaluator::start_visible(BlockIndex b) const {
  BlockIndex p = model_->blocks[b].parent;
  if (p == kNoBlock) return true;
  std::uint32_t src = vis_source_[b];
  return src == kNone ? start_vis_[p] != 0 : vis_after_[src] != 0;
}

void Evaluator::block_visibility(BlockIndex b) {
  bool vis = start_visible(b);  // R7: the parent's flag as it stands at ANIM_begin
  start_vis_[b] = vis;
  for (std::uint32_t i = showhide_begin_[b]; i < showhide_begin_[b + 1]; ++i) {
    std::uint32_t c = showhide_[i];
    if (matched_[tables_->command[c].slot]) vis = tables_->ranges[tables_->command[c].slot].show;  // later commands win
    vis_after_[c] = vis;
  }
  vis_[b] = vis;
}

void Evaluator::evaluate_all(std::span<const double> values) {
  const detail::EvalTables& t = *tables_;
  t.angles.evaluate(values, angle_);
  t.offsets.evaluate(values, offset_);
  for (std::uint32_t i = 0, n = static_cast<std::uint32_t>(t.ranges.size()); i < n; ++i) matched_[i] = t.ranges[i].matches(values);
  for (BlockIndex b = 0, n = static_cast<BlockIndex>(vis_.size()); b < n; ++b) block_visibility(b);
}

std::span<const BlockIndex> Evaluator::evaluate_changed(std::span<const DatarefId> changed,
                                                        std::span<const double> values) {
  if (++epoch_ == 0) {  // wrapped: old stamps could collide
    std::fill(seed_epoch_.begin(), seed_epoch_.end(), 0);
    epoch_ = 1;
  }
  seeds_.clear();
  changed_.clear();
  for (DatarefId id : changed)
    for (BlockIndex b : blocks_reading(id))
      if (seed_epoch_[b] != epoch_) {
        seed_epoch_[b] = epoch_;
        seeds_.push_back(b);
      }
  std::sort(seeds_.begin(), seeds_.end());

  const auto& blocks = model_->blocks;
  const detail::EvalTables& t = *tables_;
  std::uint32_t covered = 0;  // subtrees are nested or disjoint: skip seeds inside one done
  for (BlockIndex s : seeds_) {
    if (s < covered) continue;
    covered = subtree_end_[s];
    for (BlockIndex b = s; b < covered; ++b) {
      const Block& blk = blocks[b];
      // A block's frame depends on its parent's commands before its ANIM_begin (R8); inside
      // the subtree the parent was recomputed just before, so its marks are current.
      bool frame_changed = false;
      if (b != s) {
        std::uint32_t k = blk.parent_commands_before;
        frame_changed = k == 0 ? start_changed_[blk.parent] != 0 : cum_changed_[blocks[blk.parent].commands[k - 1]] != 0;
      }
      start_changed_[b] = frame_changed;
      bool vis = start_visible(b);
      start_vis_[b] = vis;
      for (std::uint32_t c : blk.commands) {
        const detail::CommandSlot& k = t.command[c];
        switch (k.kind) {
          case CommandKind::rotate:
            frame_changed |= update(angle_[k.slot], t.angles.compute(k.program, values));
            break;
          case CommandKind::translate:
            frame_changed |= update(offset_[k.slot], t.offsets.compute(k.program, values));
            break;
          case CommandKind::show:
          case CommandKind::hide:
            if ((matched_[k.slot] = t.ranges[k.program].matches(values))) vis = k.kind == CommandKind::show;
            vis_after_[c] = vis;
            break;
        }
        cum_changed_[c] = frame_changed;
      }
      if (frame_changed || (vis ? 1 : 0) != vis_[b]) changed_.push_back(b);
      vis_[b] = vis;
    }
  }
  return changed_;
}

std::span<const BlockIndex> Evaluator::blocks_reading(DatarefId id) const {
  if (static_cast<std::size_t>(id) + 1 >= reader_begin_.size()) return {};
  return {readers_.data() + reader_begin_[id], readers_.data() + reader_begin_[id + 1]};
}

Vec3 Evaluator::command_value(std::uint32_t command) const {
  if (command >= tables_->command.size()) throw std::out_of_range("Evaluator::command_value: no command " + std::to_string(command));
  return value(command);
}

}  // namespace pb::obj8
