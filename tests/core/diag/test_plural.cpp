// count_of: the noun in the right number for every count a message prints.
#include "diag/plural.hpp"

#include <gtest/gtest.h>

namespace pb {
namespace {

TEST(CountOf, OneIsSingularEverythingElsePlural) {
  EXPECT_EQ(count_of(0, "input"), "0 inputs");
  EXPECT_EQ(count_of(1, "input"), "1 input");
  EXPECT_EQ(count_of(2, "input"), "2 inputs");
  EXPECT_EQ(count_of(21, "error"), "21 errors");
}

TEST(CountOf, IrregularPluralWhenGiven) {
  EXPECT_EQ(count_of(1, "entry", "entries"), "1 entry");
  EXPECT_EQ(count_of(3, "entry", "entries"), "3 entries");
  EXPECT_EQ(count_of(2, "bus", "buses"), "2 buses");
}

}  // namespace
}  // namespace pb
