#pragma once
// What evaluation reads, copied out of the model once and laid out for the loops of
// evaluator.cpp (the model stays the source of truth). Internal to core/obj8.
//
// Values are stored per kind: a rotation's angle is one double, a translation's offset a Vec3,
// a show/hide's match a byte. Each kind has its own programs, in file order, one array per
// form of key table, so each loop reads one array front to back with no branch on the kind,
// the number of keys or the loop.
#include <cstdint>
#include <span>
#include <vector>

#include "obj8/animation.hpp"
#include "obj8/keyframes.hpp"

namespace pb::obj8::detail {

inline bool same(double a, double b) { return a == b; }
inline bool same(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// R5: ids past the span (and kNoDataref, which is huge) read 0.
inline double read(std::span<const double> values, DatarefId ref) { return ref < values.size() ? values[ref] : 0.0; }

// How a command's value is computed.
enum class Form : std::uint8_t {
  constant,  // one key (R3) or no dataref (R5): computed at construction, never again
  linear,    // two keys, no loop: one segment, extrapolated both ways (R3)
  table,     // three keys or more, no loop
  looped,    // a loop (R4), two keys or more
};

// A two-key table with no loop: its one segment and where it reads and writes.
template <class Y>
struct Linear {
  DatarefId ref;
  std::uint32_t out;  // slot of its value
  Segment<Y> s;
};

// A longer table, or one with a loop: segments [begin, begin + count), count >= 1.
template <class Y>
struct Table {
  DatarefId ref;
  std::uint32_t out;
  std::uint32_t begin, count;
  double loop;  // R4: > 0 in `looped`, 0 in `tables`
};

template <class Y>
struct Programs {
  std::vector<Linear<Y>> linear;
  std::vector<Table<Y>> tables, looped;
  std::vector<Segment<Y>> segments;

  Y at(const Segment<Y>& s, double v) const { return value_on(s, v); }
  Y at(const Table<Y>& t, double v) const {
    const Segment<Y>* s = segments.data() + t.begin;
    return value_on(s[segment_of(s, t.count, v)], v);
  }

  // The value of program i of form f (not constant) for these values.
  Y compute(Form f, std::uint32_t i, std::span<const double> values) const {
    switch (f) {
      case Form::linear: return at(linear[i].s, read(values, linear[i].ref));
      case Form::table: return at(tables[i], read(values, tables[i].ref));
      default: return at(looped[i], wrap(read(values, looped[i].ref), looped[i].loop));
    }
  }

  // Every program, into out[slot]. Covered: `values` holds every id a program reads, so no
  // read needs the R5 check (programs never read kNoDataref: those are constants).
  template <bool Covered>
  void evaluate(std::span<const double> values, std::vector<Y>& out) const {
    auto get = [values](DatarefId ref) { return Covered ? values[ref] : read(values, ref); };
    for (const Linear<Y>& p : linear) out[p.out] = at(p.s, get(p.ref));
    for (const Table<Y>& t : tables) out[t.out] = at(t, get(t.ref));
    for (const Table<Y>& t : looped) out[t.out] = at(t, wrap(get(t.ref), t.loop));
  }
};

// ANIM_show / ANIM_hide (R7): matched when lo <= value <= hi, after the loop (R4).
struct Range {
  DatarefId ref;
  bool show;
  double lo, hi, loop;
  bool matches(std::span<const double> values) const {
    double v = apply_loop(read(values, ref), loop);
    return lo <= v && v <= hi;
  }
};

// Where a command's program and value live.
struct CommandSlot {
  CommandKind kind;
  Form form;              // rotate, translate; show/hide say constant (their block's visibility evaluates them)
  std::uint32_t program;  // index into its kind's programs of its form
  std::uint32_t slot;     // index into its kind's values (show/hide: into ranges)
};

// R7 for one block: its flag starts as flags[start_from], then each of its own show/hides in
// file order sets it when matched (later commands win).
struct VisBlock {
  std::uint32_t start_from;   // the parent's start flag, the flag after the parent's last show/hide
                              // before this block began, or the constant "shown" (top level)
  std::uint32_t begin, end;   // own show/hides: ranges [begin, end)
  bool dynamic;               // some show/hide on its chain reads a dataref: its flag can change
};

struct EvalTables {
  std::vector<CommandSlot> command;  // per command of the model
  Programs<double> angles;           // rotations
  Programs<Vec3> offsets;            // translations
  std::vector<double> angle_at_start;  // per rotation: its value at construction (the constants')
  std::vector<Vec3> offset_at_start;

  // Visibility. Flags: [0, blocks) each block's start flag, then the flag after each range,
  // then a constant 1.
  std::vector<Range> ranges;         // show/hide, grouped by block (a block's own are contiguous)
  std::vector<VisBlock> vis;         // per block
  std::vector<BlockIndex> vis_dynamic;  // the blocks whose flag can change, in file order
  std::uint32_t blocks = 0;
  std::uint32_t flag_after(std::uint32_t range) const { return blocks + range; }
  std::uint32_t flag_shown() const { return blocks + static_cast<std::uint32_t>(ranges.size()); }
  std::uint32_t flags() const { return flag_shown() + 1; }

  // Incremental evaluation. Change marks: [0, commands) "this command or an earlier own one
  // (or the block's start) changed the frame", then [commands, commands + blocks) "the block's
  // start frame changed".
  std::vector<std::uint32_t> subtree_end;   // per block: one past its last descendant
  std::vector<std::uint32_t> reader_begin;  // CSR: dataref id -> blocks whose own commands read it
  std::vector<BlockIndex> readers;
  // The blocks whose own commands read `id` (none for an id no command reads). Inline: the
  // evaluation looks them up for every changed dataref (issue 28).
  std::span<const BlockIndex> readers_of(DatarefId id) const {
    if (static_cast<std::size_t>(id) + 1 >= reader_begin.size()) return {};
    return {readers.data() + reader_begin[id], readers.data() + reader_begin[id + 1]};
  }
  std::size_t ids = 0;                      // one past the largest dataref id any command reads
  std::vector<std::uint32_t> own_begin;     // CSR: block -> its own commands, in file order
  std::vector<std::uint32_t> own;
  std::vector<std::uint32_t> frame_from;    // per block: the mark its start frame follows (R8:
                                            // its parent's at the point it began); top level: unused
  std::uint32_t start_mark(BlockIndex b) const { return static_cast<std::uint32_t>(command.size()) + b; }
  std::uint32_t marks() const { return start_mark(blocks); }

  explicit EvalTables(const AnimModel& model);
};

}  // namespace pb::obj8::detail
