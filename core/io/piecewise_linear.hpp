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
// eval() is a search (a scan up to 8 points, binary beyond) and a lerp: no allocation.
#include <algorithm>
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

// Inline: every sample and every output write goes through a table (issue 28).
inline double PiecewiseLinear::eval(double x) const {
  if (points_.empty()) return x;
  if (!(x > points_.front().x)) return points_.front().y;  // also NaN -> first point: clamped
  if (x >= points_.back().x) return points_.back().y;
  // The first point with p.x > x; x lies in [prev.x, p.x). Calibration tables are short (two
  // points, most of them): a scan costs fewer instructions there than a binary search.
  const Point* first = points_.data();
  const Point* b = first + 1;
  if (points_.size() <= 8) {
    while (!(x < b->x)) ++b;  // the last point's x > x (checked above): the scan stops there
  } else {
    b = &*std::upper_bound(points_.begin(), points_.end(), x, [](double v, const Point& p) { return v < p.x; });
  }
  const Point& a = *(b - 1);
  double f = (x - a.x) / (b->x - a.x);
  return a.y + f * (b->y - a.y);
}

}  // namespace pb
