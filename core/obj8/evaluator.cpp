// Evaluation (R3-R9): command values always (one segment each, obj8/eval_tables.hpp),
// visibility for the blocks whose flag can change, frames never here (see
// evaluator_queries.cpp: only when someone asks).
#include <algorithm>
#include <ranges>
#include <stdexcept>
#include <string>

#include "obj8/animation.hpp"
#include "obj8/eval_tables.hpp"

namespace pb::obj8 {

namespace {

// The evaluator's visibility state, as plain pointers: stores of bytes may alias anything, so
// through members every one of them would reload every pointer.
struct Flags {
  std::uint8_t* flag;     // EvalTables::flags()
  std::uint8_t* matched;  // per range
  std::uint8_t* vis;      // per block
};

// R7 for each block of `blocks` (parents before children), for these values.
template <class Blocks>
void visibility(const detail::EvalTables& t, const Blocks& blocks, std::span<const double> values, Flags f) {
  const detail::VisBlock* vb = t.vis.data();
  const detail::Range* ranges = t.ranges.data();
  const std::uint32_t after = t.flag_after(0);
  for (BlockIndex b : blocks) {
    const detail::VisBlock& v = vb[b];
    std::uint8_t vis = f.flag[v.start_from];  // R7: the parent's flag as it stands at ANIM_begin
    f.flag[b] = vis;
    for (std::uint32_t i = v.begin; i < v.end; ++i) {
      bool m = ranges[i].matches(values);
      f.matched[i] = m;
      if (m) vis = ranges[i].show;  // later commands win
      f.flag[after + i] = vis;
    }
    f.vis[b] = vis;
  }
}

// Stores v in slot; true if that changed it (NaN always counts as a change).
template <class Y>
bool update(Y& slot, const Y& v) {
  bool changed = !detail::same(slot, v);
  slot = v;
  return changed;
}
}  // namespace

Evaluator::Evaluator(const AnimModel& model) : model_(&model), tables_(std::make_shared<detail::EvalTables>(model)) {
  const detail::EvalTables& t = *tables_;
  std::size_t nb = model.blocks.size();
  angle_ = t.angle_at_start;
  offset_ = t.offset_at_start;
  matched_.assign(t.ranges.size(), 0);
  flag_.assign(t.flags(), 1);
  vis_.assign(nb, 1);
  cum_changed_.assign(model.commands.size(), 0);
  start_changed_.assign(nb, 0);
  seeds_.reserve(nb);
  changed_.reserve(nb);
  seed_epoch_.assign(nb, 0);
  // Every dataref at 0; every block's flag once (evaluate_all redoes only those that can change).
  evaluate_all({});
  visibility(t, std::views::iota(BlockIndex{0}, static_cast<BlockIndex>(nb)), {}, {flag_.data(), matched_.data(), vis_.data()});
}

Vec3 Evaluator::value(std::uint32_t c) const {
  const detail::CommandSlot& k = tables_->command[c];
  switch (k.kind) {
    case CommandKind::rotate: return {angle_[k.slot], 0, 0};
    case CommandKind::translate: return offset_[k.slot];
    default: return {matched_[k.slot] ? 1.0 : 0.0, 0, 0};
  }
}

void Evaluator::evaluate_all(std::span<const double> values) {
  const detail::EvalTables& t = *tables_;
  t.angles.evaluate(values, angle_);
  t.offsets.evaluate(values, offset_);
  visibility(t, t.vis_dynamic, values, {flag_.data(), matched_.data(), vis_.data()});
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
    covered = t.subtree_end[s];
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
      for (std::uint32_t c : blk.commands) {
        const detail::CommandSlot& k = t.command[c];
        if (k.form != detail::Form::constant) {
          if (k.kind == CommandKind::rotate)
            frame_changed |= update(angle_[k.slot], t.angles.compute(k.form, k.program, values));
          else
            frame_changed |= update(offset_[k.slot], t.offsets.compute(k.form, k.program, values));
        }
        cum_changed_[c] = frame_changed;
      }
      bool vis_changed = false;
      if (t.vis[b].dynamic) {
        std::uint8_t before = vis_[b];
        visibility(t, std::span<const BlockIndex>(&b, 1), values, {flag_.data(), matched_.data(), vis_.data()});
        vis_changed = vis_[b] != before;
      }
      if (frame_changed || vis_changed) changed_.push_back(b);
    }
  }
  return changed_;
}

std::span<const BlockIndex> Evaluator::blocks_reading(DatarefId id) const {
  const auto& t = *tables_;
  if (static_cast<std::size_t>(id) + 1 >= t.reader_begin.size()) return {};
  return {t.readers.data() + t.reader_begin[id], t.readers.data() + t.reader_begin[id + 1]};
}

Vec3 Evaluator::command_value(std::uint32_t command) const {
  if (command >= tables_->command.size()) throw std::out_of_range("Evaluator::command_value: no command " + std::to_string(command));
  return value(command);
}

}  // namespace pb::obj8
