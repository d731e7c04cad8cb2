#include "io/piecewise_linear.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pb {
namespace {

PiecewiseLinear table(std::vector<Point> pts) {
  std::string why;
  auto t = PiecewiseLinear::make(std::move(pts), &why);
  EXPECT_TRUE(t) << why;
  return t ? *t : PiecewiseLinear();
}

TEST(PiecewiseLinear, DefaultIsIdentity) {
  PiecewiseLinear id;
  EXPECT_TRUE(id.is_identity());
  EXPECT_EQ(id.eval(-7.5), -7.5);
  EXPECT_EQ(id.eval(1e9), 1e9);
  EXPECT_TRUE(id.invertible());
}

TEST(PiecewiseLinear, InterpolatesBetweenPoints) {
  auto t = table({{0, 0}, {10, 100}, {20, 120}});
  EXPECT_DOUBLE_EQ(t.eval(5), 50);
  EXPECT_DOUBLE_EQ(t.eval(10), 100);
  EXPECT_DOUBLE_EQ(t.eval(15), 110);
  EXPECT_DOUBLE_EQ(t.eval(0), 0);
  EXPECT_DOUBLE_EQ(t.eval(20), 120);
}

TEST(PiecewiseLinear, ClampsOutsideTheTable) {
  auto throttle = table({{0, 0}, {1023, 1}});
  EXPECT_EQ(throttle.eval(2000), 1.0);
  EXPECT_EQ(throttle.eval(-5), 0.0);
  EXPECT_EQ(throttle.eval(std::numeric_limits<double>::infinity()), 1.0);
}

TEST(PiecewiseLinear, OnePointIsAConstant) {
  auto t = table({{3, 42}});
  EXPECT_EQ(t.eval(-100), 42);
  EXPECT_EQ(t.eval(3), 42);
  EXPECT_EQ(t.eval(100), 42);
  EXPECT_FALSE(t.invertible());
}

TEST(PiecewiseLinear, RejectsEmptyTable) {
  std::string why;
  EXPECT_FALSE(PiecewiseLinear::make({}, &why));
  EXPECT_NE(why.find("at least 1 point"), std::string::npos) << why;
}

TEST(PiecewiseLinear, RejectsNonIncreasingXNamingThePoint) {
  std::string why;
  EXPECT_FALSE(PiecewiseLinear::make({{0, 0}, {1, 1}, {1, 2}}, &why));
  EXPECT_NE(why.find("point 2: x 1 is not greater than the previous x 1"), std::string::npos) << why;
  EXPECT_FALSE(PiecewiseLinear::make({{0, 0}, {-1, 1}}, &why));
  EXPECT_NE(why.find("point 1"), std::string::npos) << why;
}

TEST(PiecewiseLinear, RejectsNonFinitePoints) {
  std::string why;
  EXPECT_FALSE(PiecewiseLinear::make({{0, 0}, {1, std::nan("")}}, &why));
  EXPECT_NE(why.find("point 1"), std::string::npos) << why;
}

TEST(PiecewiseLinear, RangesAreMinAndMaxOfYAndX) {
  auto t = table({{0, 5}, {1, -2}, {2, 3}});
  EXPECT_EQ(t.x_min(), 0);
  EXPECT_EQ(t.x_max(), 2);
  EXPECT_EQ(t.y_min(), -2);
  EXPECT_EQ(t.y_max(), 5);
}

TEST(PiecewiseLinear, InverseOfIncreasingTableRoundTrips) {
  auto t = table({{0, 1000}, {90, 1500}, {180, 2200}});
  auto inv = t.inverse();
  ASSERT_TRUE(inv);
  for (double x : {0.0, 10.0, 45.0, 90.0, 133.3, 180.0}) EXPECT_NEAR(inv->eval(t.eval(x)), x, 1e-9) << x;
}

TEST(PiecewiseLinear, InverseOfDecreasingTableRoundTrips) {
  auto t = table({{0, 2000}, {1, 1500}, {2, 1000}});
  auto inv = t.inverse();
  ASSERT_TRUE(inv);
  EXPECT_NEAR(inv->eval(1750), 0.5, 1e-12);
  EXPECT_NEAR(inv->eval(1000), 2, 1e-12);
}

TEST(PiecewiseLinear, NoInverseWhenYIsNotMonotonic) {
  auto t = table({{0, 0}, {1, 1}, {2, 1}});
  std::string why;
  EXPECT_FALSE(t.inverse(&why));
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace pb
