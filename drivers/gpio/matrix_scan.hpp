#pragma once
// The scan of a key matrix, as a state machine without I/O.
//
// One row is driven active at a time; the columns are read while it is; then the next row.
// The driver calls, on each tick of its scan timer:
//   1. read the columns (they have settled for a whole tick since the row was driven),
//   2. columns_read(levels, now): per-key debounce; returns the keys that changed,
//   3. drive row(): the scan has moved on to the next row.
// A full scan of R rows therefore takes R ticks; tick = 1 / (scan_hz * R).
//
// Each key has its own Debouncer (window `debounce`), sampled once per full scan. The first
// reading of each key after reset() is delivered as it is (the start state), undebounced.
// Pure: times are given.
#include <chrono>
#include <cstddef>
#include <vector>

#include "drivers/gpio/debouncer.hpp"

namespace pb::gpio {

class MatrixScan {
 public:
  using Clock = std::chrono::steady_clock;
  struct KeyChange {
    std::size_t row, column;
    bool pressed;
    Clock::time_point t;
  };

  MatrixScan(std::size_t rows, std::size_t columns, Clock::duration debounce);

  // Forget all key states (a reopen): the next full scan reports every key.
  void reset();
  // The row to drive now (0 .. rows-1).
  std::size_t row() const { return row_; }
  std::size_t rows() const { return rows_; }
  std::size_t columns() const { return columns_; }
  // The row output levels for row(): true for the one driven row.
  std::vector<bool> row_levels() const;
  // The columns of row() read `pressed` (one per column) at t. Advances to the next row.
  std::vector<KeyChange> columns_read(const std::vector<bool>& pressed, Clock::time_point t);
  // Whether the key is (debounced) pressed.
  bool pressed(std::size_t row, std::size_t column) const;

 private:
  std::size_t rows_, columns_;
  Clock::duration debounce_;
  std::size_t row_ = 0;
  std::vector<Debouncer> keys_;  // row-major
};

}  // namespace pb::gpio
