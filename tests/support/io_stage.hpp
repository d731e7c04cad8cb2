#pragma once
// For the core/io stage tests (axis, encoder, switch, output chain): a stage built from
// parameters its validate() must accept, a refusal failing the test with the reason; and a
// calibration table from its points.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "io/piecewise_linear.hpp"

namespace pb::test {

inline PiecewiseLinear table(std::vector<Point> pts) { return *PiecewiseLinear::make(std::move(pts)); }

// validated<OutputChain>(params)
template <class Stage, class Params>
Stage validated(Params p) {
  auto err = Stage::validate(p);
  EXPECT_FALSE(err) << *err;
  return Stage(std::move(p));
}

}  // namespace pb::test
