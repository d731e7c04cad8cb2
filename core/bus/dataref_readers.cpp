#include "bus/dataref_readers.hpp"

#include <algorithm>

namespace pb {

void DatarefReaders::resize(std::size_t n) {
  if (n > readers_.size()) readers_.resize(n);
  if (n > woken_.size()) woken_.resize(n);
}

void DatarefReaders::add(DatarefId id, Reader r) {
  if (id >= readers_.size()) resize(id + 1);
  auto& list = readers_[id];
  if (std::find(list.begin(), list.end(), r) != list.end()) return;
  list.push_back(r);
  if (r.direct || r.kind == Kind::text) woken_[id].push_back(r);
}

std::span<const DatarefReaders::Reader> DatarefReaders::of(DatarefId id) const {
  if (id >= readers_.size()) return {};
  return readers_[id];
}

}  // namespace pb
