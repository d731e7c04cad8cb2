#include "drivers/gpio/matrix_scan.hpp"

#include <stdexcept>

namespace pb::gpio {

MatrixScan::MatrixScan(std::size_t rows, std::size_t columns, Clock::duration debounce)
    : rows_(rows), columns_(columns), debounce_(debounce) {
  if (rows == 0 || columns == 0) throw std::invalid_argument("MatrixScan: a matrix needs rows and columns");
  reset();
}

void MatrixScan::reset() {
  row_ = 0;
  keys_.assign(rows_ * columns_, Debouncer(debounce_));
}

std::vector<bool> MatrixScan::row_levels() const {
  std::vector<bool> out(rows_, false);
  out[row_] = true;
  return out;
}

std::vector<MatrixScan::KeyChange> MatrixScan::columns_read(const std::vector<bool>& pressed, Clock::time_point t) {
  if (pressed.size() != columns_) throw std::invalid_argument("MatrixScan: wrong number of column levels");
  std::vector<KeyChange> out;
  for (std::size_t c = 0; c < columns_; ++c) {
    auto& key = keys_[row_ * columns_ + c];
    if (!key.known()) {
      key.reset(pressed[c]);
      out.push_back({row_, c, pressed[c], t});
      continue;
    }
    auto change = key.feed(pressed[c], t);
    if (!change) change = key.poll(t);
    if (change) out.push_back({row_, c, change->level, change->t});
  }
  row_ = (row_ + 1) % rows_;
  return out;
}

bool MatrixScan::pressed(std::size_t row, std::size_t column) const { return keys_.at(row * columns_ + column).level(); }

}  // namespace pb::gpio
