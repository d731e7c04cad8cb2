#include "io/number_text.hpp"

#include <gtest/gtest.h>

#include <utility>

namespace pb {
namespace {

TEST(NumberText, ShortestFormThatReadsBack) {
  for (const auto& [value, text] : {std::pair{0.5, "0.5"}, {1023.0, "1023"}, {-1.0, "-1"}, {0.1, "0.1"}})
    EXPECT_EQ(number_text(value), text);
  EXPECT_EQ(std::stod(number_text(1.0 / 3)), 1.0 / 3);
}

TEST(NumberText, RoundedToFourDecimalsWithoutTrailingZeros) {
  EXPECT_EQ(rounded_text(1.4142135623), "1.4142");
  EXPECT_EQ(rounded_text(90.0), "90");
  EXPECT_EQ(rounded_text(-0.00000001), "0");
  EXPECT_EQ(rounded_text(74.3), "74.3");
  EXPECT_EQ(rounded_text(2.5, 0), "2");  // printf rounds half to even
}

}  // namespace
}  // namespace pb
