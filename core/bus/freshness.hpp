#pragma once
// Whether each dataref's value was measured since the last outage of what feeds it.
//
// Why: a needle must show only what was measured. A value that was true before a device was
// unplugged, a CAN signal timed out or X-Plane went silent is not true afterwards, even when
// the same number comes back: outputs rest at park until every value they read is fresh again.
//
// The model: every dataref has at most one source (the input that writes it, or the sim link).
// A source has an epoch, advanced by every outage. A measurement stamps the dataref with its
// source's current epoch. So a dataref is
//   unknown  never measured (since load);
//   fresh    measured in its source's current epoch (after the last outage);
//   stale    measured, but in an earlier epoch: an outage came after the measurement.
// An outage never makes a value fresh again; only a new measurement does. A dataref with no
// source (nothing provides it) stays unknown unless something marks it measured.
//
// Pure (no clock, no I/O); measured()/outage()/state() allocate nothing after resize().
#include <cstdint>
#include <span>
#include <vector>

#include "dataref/dataref_table.hpp"

namespace pb {

enum class Freshness : std::uint8_t { unknown, fresh, stale };
const char* to_string(Freshness f);

class FreshnessTable {
 public:
  using SourceId = std::uint32_t;
  static constexpr SourceId kNoSource = 0xFFFFFFFFu;

  // Holds ids [0, n) (never shrinks); new ids are unknown and have no source.
  void resize(std::size_t n);
  std::size_t size() const { return stamp_.size(); }

  // A new source (no outage yet).
  SourceId add_source();
  std::size_t sources() const { return epoch_.size(); }
  // id is fed by s (one source per dataref; a later call replaces the earlier one).
  void assign(DatarefId id, SourceId s);
  SourceId source_of(DatarefId id) const { return id < source_.size() ? source_[id] : kNoSource; }

  // id was measured now. Returns true when this made it fresh (it was unknown or stale).
  // Inline where it is fresh already: every value the sim sends (issue 28).
  bool measured(DatarefId id) { return !fresh(id) && freshen(id); }
  // s lost its values: each dataref it feeds that was fresh is stale from now on. Returns true
  // when something it feeds was fresh (the outage changed what outputs may show).
  bool outage(SourceId s);

  Freshness state(DatarefId id) const;
  // Inline: asked for every output an update touches.
  bool fresh(DatarefId id) const {
    if (id >= stamp_.size() || stamp_[id] == 0) return false;
    const SourceId s = source_[id];
    return stamp_[id] == (s == kNoSource ? 1u : epoch_[s]);
  }
  // True when every id is fresh (an empty list is fresh: a constant needs no measurement).
  bool all_fresh(std::span<const DatarefId> ids) const {
    for (DatarefId id : ids)
      if (!fresh(id)) return false;
    return true;
  }
  std::uint32_t epoch(SourceId s) const { return s < epoch_.size() ? epoch_[s] : 0; }

 private:
  bool freshen(DatarefId id);  // measured() of an id that is not fresh
  // Epochs start at 1 (a dataref with no source lives in epoch 1 for ever); stamp 0 means
  // never measured.
  std::vector<std::uint32_t> epoch_;      // per source
  std::vector<std::uint32_t> live_;       // per source: datarefs fed by it that are fresh (counts)
  std::vector<SourceId> source_;          // per dataref
  std::vector<std::uint32_t> stamp_;      // per dataref: its source's epoch at the last measurement
};

}  // namespace pb
