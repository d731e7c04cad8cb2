// MatrixScan: one row at a time, keys debounced per key, start state reported once.
#include "drivers/gpio/matrix_scan.hpp"

#include <gtest/gtest.h>

#include <set>

namespace pb::gpio {
namespace {

using namespace std::chrono_literals;
using T = MatrixScan::Clock::time_point;
const T t0{std::chrono::seconds(10)};

// Runs one full scan of a simulated keyboard where `down` holds the pressed (row, column)
// keys; returns the changes. Checks that exactly the current row is driven.
std::vector<MatrixScan::KeyChange> full_scan(MatrixScan& s, const std::set<std::pair<std::size_t, std::size_t>>& down, T& t,
                                             MatrixScan::Clock::duration tick) {
  std::vector<MatrixScan::KeyChange> out;
  for (std::size_t i = 0; i < s.rows(); ++i) {
    const auto levels = s.row_levels();
    std::size_t driven = 0;
    for (std::size_t r = 0; r < levels.size(); ++r) driven += levels[r];
    EXPECT_EQ(driven, 1u);
    EXPECT_TRUE(levels[s.row()]);
    std::vector<bool> cols(s.columns(), false);
    for (auto [r, c] : down)
      if (r == s.row()) cols[c] = true;
    for (auto& k : s.columns_read(cols, t)) out.push_back(k);
    t += tick;
  }
  return out;
}

TEST(GpioMatrixScan, RowsAreDrivenInTurn) {
  MatrixScan s(3, 2, 0ms);
  EXPECT_EQ(s.row(), 0u);
  s.columns_read({false, false}, t0);
  EXPECT_EQ(s.row(), 1u);
  s.columns_read({false, false}, t0);
  EXPECT_EQ(s.row(), 2u);
  s.columns_read({false, false}, t0);
  EXPECT_EQ(s.row(), 0u);
}

TEST(GpioMatrixScan, FirstFullScanReportsEveryKeyOnce) {
  MatrixScan s(3, 3, 20ms);
  T t = t0;
  auto first = full_scan(s, {{1, 2}}, t, 1ms);
  ASSERT_EQ(first.size(), 9u);
  for (const auto& k : first) EXPECT_EQ(k.pressed, k.row == 1 && k.column == 2) << k.row << "," << k.column;
  EXPECT_TRUE(full_scan(s, {{1, 2}}, t, 1ms).empty());
}

TEST(GpioMatrixScan, PressIsTheRightKeyAfterTheDebounceWindow) {
  MatrixScan s(3, 3, 10ms);
  T t = t0;
  full_scan(s, {}, t, 2ms);  // start state: all up; a full scan is 6 ms
  const T pressed_at = t;
  EXPECT_TRUE(full_scan(s, {{2, 0}}, t, 2ms).empty());  // seen once: pending
  std::vector<MatrixScan::KeyChange> got;
  for (int i = 0; i < 3 && got.empty(); ++i) got = full_scan(s, {{2, 0}}, t, 2ms);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].row, 2u);
  EXPECT_EQ(got[0].column, 0u);
  EXPECT_TRUE(got[0].pressed);
  EXPECT_GE(got[0].t, pressed_at);
  EXPECT_TRUE(s.pressed(2, 0));
}

TEST(GpioMatrixScan, ABounceShorterThanTheWindowIsNotAPress) {
  MatrixScan s(2, 2, 10ms);
  T t = t0;
  full_scan(s, {}, t, 2ms);
  full_scan(s, {{0, 1}}, t, 2ms);  // one scan closed
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(full_scan(s, {}, t, 2ms).empty());
  EXPECT_FALSE(s.pressed(0, 1));
}

TEST(GpioMatrixScan, ZeroDebounceReportsPressAndReleaseAtOnce) {
  MatrixScan s(2, 2, 0ms);
  T t = t0;
  full_scan(s, {}, t, 1ms);
  auto down = full_scan(s, {{1, 1}}, t, 1ms);
  ASSERT_EQ(down.size(), 1u);
  EXPECT_TRUE(down[0].pressed);
  auto up = full_scan(s, {}, t, 1ms);
  ASSERT_EQ(up.size(), 1u);
  EXPECT_FALSE(up[0].pressed);
  EXPECT_EQ(up[0].row, 1u);
  EXPECT_EQ(up[0].column, 1u);
}

TEST(GpioMatrixScan, ResetReportsTheStartStateAgain) {
  MatrixScan s(1, 2, 0ms);
  T t = t0;
  full_scan(s, {}, t, 1ms);
  s.reset();
  EXPECT_EQ(full_scan(s, {}, t, 1ms).size(), 2u);
}

TEST(GpioMatrixScan, WrongColumnCountIsRejected) {
  MatrixScan s(2, 3, 0ms);
  EXPECT_THROW(s.columns_read({true}, t0), std::invalid_argument);
}

}  // namespace
}  // namespace pb::gpio
