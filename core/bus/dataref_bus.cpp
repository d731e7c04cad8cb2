#include "bus/dataref_bus.hpp"

#include <algorithm>
#include <cmath>

namespace pb {

void DatarefBus::resize(std::size_t n) {
  if (n <= values_.size()) return;
  values_.resize(n, 0.0);
  in_changed_.resize(n, 0);
  changed_.reserve(n);  // every id at most once: never reallocates in set()
  writers_.resize(n);
}

void DatarefBus::clear_changed() {
  for (DatarefId id : changed_) in_changed_[id] = 0;
  changed_.clear();
}

std::optional<std::string> DatarefBus::claim_writer(DatarefId id, std::string writer_description) {
  if (id >= writers_.size()) resize(static_cast<std::size_t>(id) + 1);
  auto& w = writers_[id];
  if (w && *w != writer_description) return *w;
  w = std::move(writer_description);
  return std::nullopt;
}

std::optional<std::string> DatarefBus::writer_of(DatarefId id) const {
  if (id >= writers_.size()) return std::nullopt;
  return writers_[id];
}

void DatarefBus::release_writer(DatarefId id) {
  if (id < writers_.size()) writers_[id].reset();
}

}  // namespace pb
