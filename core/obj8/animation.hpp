#pragma once
// Public surface of the OBJ8 animation engine (rules R0-R10 of
// ../shared/design/animation-semantics.md). Everything here is pure: text in, numbers out.
//
// Lifecycle: parse() once at load (names interned into the caller's DatarefTable), then build
// an Evaluator over the model and call evaluate_all() / evaluate_changed() as values change.
// The evaluation path allocates nothing.
#include <array>
#include <cstdint>
#include <memory>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dataref/dataref_table.hpp"
#include "diag/diagnostic.hpp"

namespace pb::obj8 {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

// 4x4, row-major storage, column vectors (translation in the last column): m[r*4 + c].
using Mat4 = std::array<double, 16>;
Mat4 identity();

using BlockIndex = std::uint32_t;
inline constexpr BlockIndex kNoBlock = 0xFFFFFFFFu;

enum class CommandKind : std::uint8_t { rotate, translate, show, hide };

struct Key {
  double input = 0;  // dataref value
  Vec3 output;       // rotate: output.x is the angle in degrees; translate: the offset
};

struct Command {
  CommandKind kind = CommandKind::rotate;
  int line = 0;                     // 1-based line in the source
  DatarefId dataref = kNoDataref;   // kNoDataref: none / no_ref / missing: reads 0 (R5)
  Vec3 axis;                        // rotate: normalised axis (R8)
  std::vector<Key> keys;            // rotate/translate: sorted, duplicates folded (R1, R2)
  double show_lo = 0, show_hi = 0;  // show/hide range (R7)
  double loop = 0;                  // ANIM_keyframe_loop (R4); 0 = none
  int dataref_column = 0;           // 1-based column of the dataref token; 0 if there was none
};

struct TrisRange {
  long long offset = 0, count = 0;
  int line = 0;
};

struct Block {
  int line = 0;                    // line of its ANIM_begin
  int end_line = 0;                // line of its ANIM_end
  // The name an exporter wrote before its ANIM_begin (XPlane2Blender: "# 1 Empty: Airspeed
  // Empty"), "" if none; and the names of the objects it draws ("# 2 Object: Airspeed Needle"
  // before a TRIS of this block).
  std::string name;
  std::vector<std::string> objects;
  BlockIndex parent = kNoBlock;
  std::uint32_t depth = 0;         // 0 for a top-level block
  // Its own commands, in file order, as indices into AnimModel::commands.
  std::vector<std::uint32_t> commands;
  // How many of the parent's own commands stood before this block's ANIM_begin (R8, R10).
  std::uint32_t parent_commands_before = 0;
  std::vector<TrisRange> tris;     // TRIS lines that stand directly in this block (R0a)
};

struct AnimModel {
  std::vector<Block> blocks;       // in file order (order of ANIM_begin)
  std::vector<Command> commands;   // all commands, file order
};

struct ParseOptions {
  std::string file;                // named in diagnostics
  // Animation commands kept before the file is refused (the panel loader passes
  // config::kMaxObjCommands; geometry lines are skipped, not counted).
  std::size_t max_commands = std::numeric_limits<std::size_t>::max();
};

// Whole OBJ8 file or bare snippet (R0). Errors and warnings go to `diags` (file, line, column);
// returns nullopt if there was an error.
std::optional<AnimModel> parse(std::string_view text, const ParseOptions& options,
                               DatarefTable& names, Diagnostics& diags);

// Appends `part` to `into` as further top-level blocks (block and command indices shifted),
// and returns the index `part`'s block 0 got. Top-level blocks are independent (R7 restores
// the flag at every ANIM_end, R8 starts each frame at the root), so one evaluator over the
// concatenation gives each part exactly what its own evaluator would, and a panel of many
// small animations is evaluated as one model: one incremental pass per change, one block
// lookup per dataref, instead of one evaluator call per animation.
BlockIndex append_model(AnimModel& into, const AnimModel& part);

// Which block an output binds to (panel config `block:`). Exactly one field is set.
struct BlockSelector {
  std::optional<int> line{};               // line of the block's ANIM_begin
  std::optional<long long> tris_offset{};  // a TRIS offset drawn in the block
  std::optional<std::string> dataref{};    // a dataref the block's own commands read
  std::optional<std::string> name{};       // the block's name, or of an object it draws
};
// The block, or a message naming what matched (none, or several), with the file's blocks
// listed (block_list) and "did you mean" for a misspelt name or dataref. A line inside a
// block (not its ANIM_begin) is an error that names the block it is in.
std::variant<BlockIndex, std::string> select_block(const AnimModel& model, const DatarefTable& names,
                                                  const BlockSelector& selector);

// One block as lists show it: its line, name, the datarefs its own commands read, and each
// moving axis with its range and key range, e.g.
//   line 23 "Airspeed Empty": reads sim/cockpit2/gauges/indicators/airspeed_kts_pilot;
//   rotation about [0, 1, 0]: -300 to 0 degrees over keys 0 to 200
std::string describe_block(const AnimModel& model, const DatarefTable& names, BlockIndex b);
// The blocks, one per line, each line "\n  " + describe_block(); after `max` of them
// "\n  and N more".
std::string block_list(const AnimModel& model, const DatarefTable& names, const std::vector<BlockIndex>& blocks,
                       std::size_t max = 20);
// Adds `delta` to every line number of the model (a snippet's lines -> its panel file's).
void shift_lines(AnimModel& model, int delta);

namespace detail {
struct EvalTables;
}

// rotation_about() of one block and axis, resolved once: the angle slots that count and their
// signs. An output reads it every time its block changes, so the chain walk and the axis
// tests are paid at wiring, not per sample. Valid for the evaluator that made it and its copies.
struct RotationQuery {
  struct Term {
    std::uint32_t slot;  // the rotation's angle slot
    bool minus;          // antiparallel to the axis
  };
  std::vector<Term> terms;  // in the order rotation_about() sums them (block to root)
};

class Evaluator {
 public:
  // The model must outlive the evaluator. Construction evaluates once with every dataref at 0,
  // so the queries below are valid at once. Copyable (a copy shares the model).
  explicit Evaluator(const AnimModel& model);

  // values[id] is dataref id's value; ids past values.size() read 0 (R5).
  void evaluate_all(std::span<const double> values);
  // Recompute only the blocks whose own commands read a changed dataref, and their
  // descendants. `values` holds every dataref's current value, as for evaluate_all; ids that no
  // block reads (or kNoDataref) are ignored. Returns the blocks whose state (frame or
  // visibility, R9) changed, in file order (valid until the next call).
  std::span<const BlockIndex> evaluate_changed(std::span<const DatarefId> changed,
                                               std::span<const double> values);

  bool visible(BlockIndex b) const;
  // R10: sum of rotations on the block's chain about axis (parallel +, antiparallel -).
  double rotation_about(BlockIndex b, Vec3 axis) const;
  RotationQuery rotation_query(BlockIndex b, Vec3 axis) const;
  // Equal to rotation_about(b, axis) for the query's b and axis (summed in the same order).
  // Inline: an output's value on every change it reads (issue 28).
  double rotation_of(const RotationQuery& q) const {
    double sum = 0;
    for (const auto& t : q.terms) {
      if (t.minus) sum -= angle_[t.slot];
      else sum += angle_[t.slot];
    }
    return sum;
  }
  // The axis of the rotation that moves on the block's chain (obj8/motion.hpp: constant
  // rotations belong to the frame); nullopt when none moves or several axes move.
  std::optional<Vec3> default_axis(BlockIndex b) const;
  // R10: component along axis (normalised here) of the block's frame origin in the root frame.
  // frame() and translation_along() build the frame on request (sin/cos per rotation on the chain).
  double translation_along(BlockIndex b, Vec3 axis) const;
  // R9: the block's frame after its own commands.
  Mat4 frame(BlockIndex b) const;
  // Current value of one command: angle (rotate, in .x), offset (translate), matched (show/hide, .x 0/1).
  Vec3 command_value(std::uint32_t command) const;

  // Blocks whose own commands read this dataref (for wiring outputs to the bus).
  std::span<const BlockIndex> blocks_reading(DatarefId id) const;

 private:
  Vec3 value(std::uint32_t c) const;  // what command_value() returns, unchecked
  // R8: left-multiplies m by the transforms of commands [0, count) of block b, last first.
  void premultiply_own(BlockIndex b, std::uint32_t count, Mat4& m) const;

  const AnimModel* model_;
  // What evaluation reads, laid out for it (obj8/eval_tables.hpp); never changes after
  // construction, so copies share it.
  std::shared_ptr<const detail::EvalTables> tables_;
  std::vector<double> angle_;               // per rotation: degrees
  std::vector<Vec3> offset_;                // per translation
  std::vector<std::uint8_t> matched_;       // per show/hide: its range matches (R7)
  std::vector<std::uint8_t> flag_;          // visibility flags along the file (EvalTables::flags())
  std::vector<std::uint8_t> vis_;           // per block: flag after its own commands (R9)
  // Scratch of evaluate_changed, sized at construction so that it never allocates.
  std::vector<BlockIndex> seeds_, changed_;  // one slot per block; the first n are used
  std::vector<std::uint32_t> seed_epoch_;
  std::uint32_t epoch_ = 0;
  std::vector<std::uint8_t> mark_;           // change marks (EvalTables::marks())
};

}  // namespace pb::obj8
