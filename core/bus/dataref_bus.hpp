#pragma once
// The dataref bus: the one place every current dataref value lives, indexed by DatarefId.
//
// Why a bus: a value enters once (from an input or from the sim), lands here once, and every
// consumer reads it here. The bus records which ids changed so the runtime wakes exactly the
// animation blocks and outputs that read them, and it enforces one writer per dataref (LinuxCNC
// HAL's rule, checked at load so "written by both X and Y" is a config error, not a fight).
//
// Lifecycle:
//   load:   resize(table.size()) after every name is interned; claim_writer() for each input
//           and link that writes (who reads what: bus/dataref_readers.hpp).
//   run:    set() from inputs / the sim; after a batch, walk changed(), wake its readers;
//           clear_changed().
//   reload: build a fresh bus (cheap) rather than un-claiming piece by piece.
//
// Values: ids never set (or beyond size()) read 0, like a dataref the sim does not know.
// -0.0 is stored as 0.0 (so "changed" never fires for a sign flip of zero); NaN is never stored:
// set() rejects it and counts it in nan_rejected(). Infinities are stored (they are ordered).
//
// Allocation: set()/get()/changed()/clear_changed() allocate nothing as long as the id is
// below size(); set() on a larger id grows the bus (allowed, but it allocates: resize at load).
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dataref/dataref_table.hpp"

namespace pb {

class DatarefBus {
 public:
  DatarefBus() = default;
  explicit DatarefBus(std::size_t size) { resize(size); }

  // Grows to hold ids [0, n) (never shrinks). New values read 0, no writer.
  void resize(std::size_t n);
  std::size_t size() const { return values_.size(); }

  // Stores v; returns true when the stored value changed (and then id joins changed()).
  // NaN: rejected, returns false, nan_rejected() counts it.
  [[gnu::always_inline]] bool set(DatarefId id, double v);
  double get(DatarefId id) const { return id < values_.size() ? values_[id] : 0.0; }
  std::span<const double> values() const { return values_; }

  // Ids whose value changed since the last clear_changed(): each at most once, in the order
  // of their first change. (A value changed and changed back still appears: consumers re-read.)
  std::span<const DatarefId> changed() const { return changed_; }
  void clear_changed();

  std::uint64_t nan_rejected() const { return nan_rejected_; }

  // One writer per dataref. Returns nullopt when the claim succeeded (or `writer` already
  // holds it: same description); otherwise the description of the writer that holds it, so
  // config can say "sim/x written by both <that> and <this>".
  std::optional<std::string> claim_writer(DatarefId id, std::string writer_description);
  // The description of the writer of id, or nullopt if nobody claimed it.
  std::optional<std::string> writer_of(DatarefId id) const;
  void release_writer(DatarefId id);


 private:
  std::vector<double> values_;
  std::vector<std::uint8_t> in_changed_;  // per id: already in changed_ (dedup without search)
  std::vector<DatarefId> changed_;        // capacity == size(): push_back never reallocates
  std::vector<std::optional<std::string>> writers_;
  std::uint64_t nan_rejected_ = 0;
};

// Inline: every sample and every sim value is stored here (issue 28: a call less on the path).
inline bool DatarefBus::set(DatarefId id, double v) {
  if (std::isnan(v)) {
    ++nan_rejected_;
    return false;
  }
  if (v == 0.0) v = 0.0;  // -0.0 == 0.0: store the one zero
  if (id >= values_.size()) resize(static_cast<std::size_t>(id) + 1);
  // Compare bit-identical values only; -0.0 is already folded, NaN never stored.
  if (values_[id] == v) return false;
  values_[id] = v;
  if (!in_changed_[id]) {
    in_changed_[id] = 1;
    changed_.push_back(id);
  }
  return true;
}

}  // namespace pb
