#include "io/number_text.hpp"

#include <gtest/gtest.h>

namespace pb {
namespace {

TEST(NumberText, ShortestFormThatReadsBack) {
  EXPECT_EQ(number_text(0.5), "0.5");
  EXPECT_EQ(number_text(1023), "1023");
  EXPECT_EQ(number_text(-1), "-1");
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(std::stod(number_text(1.0 / 3)), 1.0 / 3);
}

}  // namespace
}  // namespace pb
