#pragma once
// A calibration table: y as a piecewise-linear function of x through points (x, y).
//
// Used wherever a user maps one unit to another: an axis's `calibrate` (raw -> value), a
// response `curve` table, an encoder's `accel` table (detents/s -> multiplier), an output's
// `calibrate` (block value -> device units, because gauge faces are not linear).
//
// Rules:
//   - at least 1 point; 1 point = a constant;
//   - x strictly increasing, every x and y finite (make() says which point is wrong);
//   - eval() clamps outside the table: a throttle calibrated [[0,0],[1023,1]] never gives
//     more than 1 or less than 0, whatever the raw value;
//   - a default-constructed table is the identity (no calibration given): eval(x) == x.
//
// inverse(): when y is strictly monotonic (increasing or decreasing) and there are at least
// 2 points, the table from y back to x (used to know where a device is in `from` units when
// it reports its position in device units). The identity inverts to the identity.
//
// eval() is a binary search and a lerp: no allocation.
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace pb {

struct Point {
  double x = 0;
  double y = 0;
};

class PiecewiseLinear {
 public:
  // The identity (no table).
  PiecewiseLinear() = default;

  // nullopt with *why set (naming the index of the bad point, 0-based) when the points are
  // not a valid table.
  static std::optional<PiecewiseLinear> make(std::vector<Point> points, std::string* why = nullptr);
  // The error make() would give, or nullopt when valid.
  static std::optional<std::string> validate(std::span<const Point> points);

  double eval(double x) const;

  bool is_identity() const { return points_.empty(); }
  std::span<const Point> points() const { return points_; }

  // Range of x covered by the table (identity: -inf..+inf).
  double x_min() const;
  double x_max() const;
  // Range of eval()'s output (identity: -inf..+inf). For a table: min and max of the y.
  double y_min() const;
  double y_max() const;

  // y strictly increasing or strictly decreasing over >= 2 points (identity: true).
  bool invertible() const;
  // nullopt with *why set when !invertible().
  std::optional<PiecewiseLinear> inverse(std::string* why = nullptr) const;

 private:
  explicit PiecewiseLinear(std::vector<Point> points) : points_(std::move(points)) {}
  std::vector<Point> points_;  // empty = identity
};

}  // namespace pb
