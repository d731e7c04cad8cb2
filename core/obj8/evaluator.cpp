// Evaluation (R3-R9): command values always (one segment each, obj8/eval_tables.hpp),
// visibility for the blocks whose flag can change, frames never here (see
// evaluator_queries.cpp: only when someone asks).
#include <algorithm>
#include <numeric>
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
  mark_.assign(t.marks(), 0);
  seeds_.assign(nb, 0);
  changed_.assign(nb, 0);
  seed_epoch_.assign(nb, 0);
  // Every dataref at 0; every block's flag once (evaluate_all redoes only those that can change).
  evaluate_all({});
  // Every block, as a plain list (clang 14 cannot iterate views::iota with g++ 12's <ranges>,
  // which the fuzz build needs).
  std::vector<BlockIndex> all(nb);
  std::iota(all.begin(), all.end(), BlockIndex{0});
  visibility(t, all, {}, {flag_.data(), matched_.data(), vis_.data()});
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
  if (values.size() >= t.ids) {
    t.angles.evaluate<true>(values, angle_);
    t.offsets.evaluate<true>(values, offset_);
  } else {
    t.angles.evaluate<false>(values, angle_);
    t.offsets.evaluate<false>(values, offset_);
  }
  visibility(t, t.vis_dynamic, values, {flag_.data(), matched_.data(), vis_.data()});
}

std::span<const BlockIndex> Evaluator::evaluate_changed(std::span<const DatarefId> changed,
                                                        std::span<const double> values) {
  const detail::EvalTables& t = *tables_;
  if (++epoch_ == 0) {  // wrapped: old stamps could collide
    std::fill(seed_epoch_.begin(), seed_epoch_.end(), 0);
    epoch_ = 1;
  }
  // The blocks whose own commands read a changed dataref, once each, in file order.
  BlockIndex* seeds = seeds_.data();
  std::uint32_t* stamp = seed_epoch_.data();
  const std::uint32_t epoch = epoch_;
  std::size_t n_seeds = 0;
  for (DatarefId id : changed)
    for (BlockIndex b : t.readers_of(id))
      if (stamp[b] != epoch) {
        stamp[b] = epoch;
        seeds[n_seeds++] = b;
      }
  // Often in order already: a sim packet's or an input batch's datarefs come in the order they
  // were subscribed or bound, which is often the file's order of the blocks that read them. The
  // check is one pass; the sort it saves was a fifth of this function in a 2,000-dataref X-Plane
  // panel (bench_xplane_panel under callgrind: 194 -> 157 instructions per value, of 924).
  if (n_seeds > 1 && !std::is_sorted(seeds, seeds + n_seeds)) std::sort(seeds, seeds + n_seeds);

  // Plain pointers: the byte stores below may alias anything, members would be reloaded.
  const detail::CommandSlot* cmd = t.command.data();
  const std::uint32_t* own = t.own.data();
  const std::uint32_t* own_begin = t.own_begin.data();
  const std::uint32_t* frame_from = t.frame_from.data();
  const std::uint32_t start_mark = t.start_mark(0);
  std::uint8_t* mark = mark_.data();
  double* angle = angle_.data();
  Vec3* offset = offset_.data();
  BlockIndex* out = changed_.data();
  std::size_t n_out = 0;
  const Flags flags{flag_.data(), matched_.data(), vis_.data()};

  std::uint32_t covered = 0;  // subtrees are nested or disjoint: skip seeds inside one done
  for (std::size_t i = 0; i < n_seeds; ++i) {
    const BlockIndex s = seeds[i];
    if (s < covered) continue;
    covered = t.subtree_end[s];
    for (BlockIndex b = s; b < covered; ++b) {
      // A block's frame depends on its parent's commands before its ANIM_begin (R8); inside
      // the subtree the parent was recomputed just before, so its marks are current.
      bool frame_changed = b != s && mark[frame_from[b]] != 0;
      mark[start_mark + b] = frame_changed;
      for (std::uint32_t j = own_begin[b]; j < own_begin[b + 1]; ++j) {
        const std::uint32_t c = own[j];
        const detail::CommandSlot& k = cmd[c];
        if (k.form != detail::Form::constant) {
          if (k.kind == CommandKind::rotate)
            frame_changed |= update(angle[k.slot], t.angles.compute(k.form, k.program, values));
          else
            frame_changed |= update(offset[k.slot], t.offsets.compute(k.form, k.program, values));
        }
        mark[c] = frame_changed;
      }
      bool vis_changed = false;
      if (t.vis[b].dynamic) {
        const std::uint8_t before = flags.vis[b];
        visibility(t, std::span<const BlockIndex>(&b, 1), values, flags);
        vis_changed = flags.vis[b] != before;
      }
      if (frame_changed || vis_changed) out[n_out++] = b;
    }
  }
  return {out, n_out};
}

std::span<const BlockIndex> Evaluator::blocks_reading(DatarefId id) const { return tables_->readers_of(id); }

Vec3 Evaluator::command_value(std::uint32_t command) const {
  if (command >= tables_->command.size()) throw std::out_of_range("Evaluator::command_value: no command " + std::to_string(command));
  return value(command);
}

}  // namespace pb::obj8
