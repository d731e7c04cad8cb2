#include "io/piecewise_linear.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/number_text.hpp"

namespace pb {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

std::optional<std::string> PiecewiseLinear::validate(std::span<const Point> points) {
  if (points.empty()) return "a table needs at least 1 point [x, y]";
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      return "point " + std::to_string(i) + ": x and y must be finite numbers";
    if (i > 0 && !(p.x > points[i - 1].x))
      return "point " + std::to_string(i) + ": x " + number_text(p.x) + " is not greater than the previous x " +
             number_text(points[i - 1].x) + " (x must be strictly increasing)";
  }
  return std::nullopt;
}

std::optional<PiecewiseLinear> PiecewiseLinear::make(std::vector<Point> points, std::string* why) {
  if (auto err = validate(points)) {
    if (why) *why = *err;
    return std::nullopt;
  }
  return PiecewiseLinear(std::move(points));
}

double PiecewiseLinear::x_min() const { return points_.empty() ? -kInf : points_.front().x; }
double PiecewiseLinear::x_max() const { return points_.empty() ? kInf : points_.back().x; }

double PiecewiseLinear::y_min() const {
  if (points_.empty()) return -kInf;
  return std::min_element(points_.begin(), points_.end(), [](auto& a, auto& b) { return a.y < b.y; })->y;
}

double PiecewiseLinear::y_max() const {
  if (points_.empty()) return kInf;
  return std::max_element(points_.begin(), points_.end(), [](auto& a, auto& b) { return a.y < b.y; })->y;
}

bool PiecewiseLinear::invertible() const {
  if (points_.empty()) return true;
  if (points_.size() < 2) return false;
  bool up = points_[1].y > points_[0].y;
  for (std::size_t i = 1; i < points_.size(); ++i) {
    double d = points_[i].y - points_[i - 1].y;
    if (up ? !(d > 0) : !(d < 0)) return false;
  }
  return true;
}

std::optional<PiecewiseLinear> PiecewiseLinear::inverse(std::string* why) const {
  if (points_.empty()) return PiecewiseLinear();
  if (!invertible()) {
    if (why)
      *why = points_.size() < 2 ? "a table of 1 point is a constant and has no inverse"
                                : "the table's y values are not strictly increasing or decreasing, so it has no inverse";
    return std::nullopt;
  }
  std::vector<Point> inv;
  inv.reserve(points_.size());
  for (const auto& p : points_) inv.push_back({p.y, p.x});
  if (inv.front().x > inv.back().x) std::reverse(inv.begin(), inv.end());
  return PiecewiseLinear(std::move(inv));
}

}  // namespace pb
