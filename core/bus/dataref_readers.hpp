#pragma once
// Who reads each dataref, in one index: the numeric outputs whose value or freshness depends on
// it, and the text outputs that show it. Built once when the panel is wired; read on every
// change. An output reads a dataref directly (`from: DATAREF`: its value is the dataref's, so a
// change of the value wakes it) or through an animation block (the engine says which blocks a
// change moved; the index says which outputs wait for its freshness).
//
// Pure: ids and indices only.
#include <cstdint>
#include <span>
#include <vector>

#include "dataref/dataref_table.hpp"

namespace pb {

class DatarefReaders {
 public:
  enum class Kind : std::uint8_t { output, text };
  struct Reader {
    Kind kind = Kind::output;
    bool direct = false;     // an output whose value is the dataref's (texts are always direct)
    std::uint32_t index = 0;  // into the runtime's outputs, or its text outputs
    bool operator==(const Reader&) const = default;
  };

  void resize(std::size_t n);
  std::size_t size() const { return readers_.size(); }
  // Each reader once per dataref (a second add of the same one is ignored); grows as needed.
  void add(DatarefId id, Reader r);
  std::span<const Reader> of(DatarefId id) const;
  // Only the readers a change of the value itself wakes (direct outputs and texts), for the
  // per-change loop: most datarefs are read through a block, which the engine wakes instead
  // (issue 28: the loop no longer walks, and skips, those).
  std::span<const Reader> woken_by(DatarefId id) const {
    if (id >= woken_.size()) return {};
    return woken_[id];
  }

 private:
  std::vector<std::vector<Reader>> readers_;
  std::vector<std::vector<Reader>> woken_;  // the direct ones of readers_, in the same order
};

}  // namespace pb
