// What outputs read from an evaluated model (R9, R10). Frames cost sin/cos per rotation, so
// they are built here on request, never during evaluate_*().
#include "obj8/animation.hpp"
#include "obj8/chain.hpp"
#include "obj8/eval_tables.hpp"
#include "obj8/mat4.hpp"
#include "obj8/motion.hpp"

namespace pb::obj8 {

namespace {
// Axes closer than this to (anti)parallel count as the same axis (R10). Exporters write axes
// with 8 digits, so real "same" axes differ by ~1e-8 in direction: dot ~ 1 - 1e-16.
constexpr double kParallel = 1 - 1e-9;

using detail::for_chain;
}  // namespace

bool Evaluator::visible(BlockIndex b) const { return vis_.at(b) != 0; }

namespace {
// R10's terms of block b's chain about `axis` (unit length): f(angle slot, antiparallel) for
// each rotation parallel or antiparallel to it, block to root. One walk for rotation_about()
// and rotation_query(), so the two cannot disagree.
template <typename F>
void for_rotation_terms(const AnimModel& model, const detail::EvalTables& tables, BlockIndex b, Vec3 axis, F&& f) {
  for_chain(model, b, [&](BlockIndex blk, std::uint32_t count) {
    const auto& own = model.blocks[blk].commands;
    for (std::uint32_t i = 0; i < count; ++i) {
      std::uint32_t c = own[i];
      const detail::CommandSlot& k = tables.command[c];
      if (k.kind != CommandKind::rotate) continue;
      double d = dot(model.commands[c].axis, axis);
      if (d >= kParallel) f(k.slot, false);
      else if (d <= -kParallel) f(k.slot, true);
    }
    return true;
  });
}
}  // namespace

double Evaluator::rotation_about(BlockIndex b, Vec3 axis) const {
  auto a = normalised(axis);
  if (!a || b >= vis_.size()) return 0;
  double sum = 0;
  // Never wrapped: 720 is 720.
  for_rotation_terms(*model_, *tables_, b, *a, [&](std::uint32_t slot, bool minus) {
    if (minus) sum -= angle_[slot];
    else sum += angle_[slot];
  });
  return sum;
}

RotationQuery Evaluator::rotation_query(BlockIndex b, Vec3 axis) const {
  RotationQuery q;
  auto a = normalised(axis);
  if (!a || b >= vis_.size()) return q;
  for_rotation_terms(*model_, *tables_, b, *a,
                     [&](std::uint32_t slot, bool minus) { q.terms.push_back({slot, minus}); });
  return q;
}

std::optional<Vec3> Evaluator::default_axis(BlockIndex b) const {
  // The rotation that moves: a constant one (a gauge face's tilt) belongs to the frame.
  if (b >= vis_.size()) return std::nullopt;
  return moving_rotation_axis(*model_, b);
}

void Evaluator::premultiply_own(BlockIndex b, std::uint32_t count, Mat4& m) const {
  const auto& own = model_->blocks[b].commands;
  for (std::uint32_t i = count; i > 0; --i) {
    std::uint32_t c = own[i - 1];
    const detail::CommandSlot& k = tables_->command[c];
    if (k.kind == CommandKind::rotate)
      m = multiply(rotation(model_->commands[c].axis, angle_[k.slot]), m);
    else if (k.kind == CommandKind::translate)
      m = multiply(translation(offset_[k.slot]), m);
  }
}

Mat4 Evaluator::frame(BlockIndex b) const {
  // R8: root * ... * parent's commands before b began * b's own commands, in file order.
  // Built from the block up by left-multiplying, so no chain has to be stored.
  Mat4 m = identity();
  if (b >= vis_.size()) return m;
  for_chain(*model_, b, [&](BlockIndex blk, std::uint32_t count) {
    premultiply_own(blk, count, m);
    return true;
  });
  return m;
}

double Evaluator::translation_along(BlockIndex b, Vec3 axis) const {
  auto a = normalised(axis);
  if (!a) return 0;
  Mat4 m = frame(b);
  return m[3] * a->x + m[7] * a->y + m[11] * a->z;
}

}  // namespace pb::obj8
