// Who reads each dataref (core/bus/dataref_readers): one index for outputs and texts.
#include "bus/dataref_readers.hpp"

#include <gtest/gtest.h>

namespace pb {
namespace {

using Reader = DatarefReaders::Reader;
using Kind = DatarefReaders::Kind;

TEST(DatarefReaders, EachReaderOncePerDatarefInTheOrderAdded) {
  DatarefReaders r;
  r.resize(3);
  r.add(2, {Kind::output, false, 10});
  r.add(2, {Kind::text, true, 0});
  r.add(2, {Kind::output, false, 10});  // the same output through a second block: once
  r.add(2, {Kind::output, true, 11});
  const auto of = r.of(2);
  ASSERT_EQ(of.size(), 3u);
  EXPECT_EQ(of[0], (Reader{Kind::output, false, 10}));
  EXPECT_EQ(of[1], (Reader{Kind::text, true, 0}));
  EXPECT_EQ(of[2], (Reader{Kind::output, true, 11}));
  EXPECT_TRUE(r.of(0).empty());
  EXPECT_TRUE(r.of(99).empty()) << "beyond the index: nobody";
}

TEST(DatarefReaders, GrowsForALaterId) {
  DatarefReaders r;
  r.add(7, {Kind::text, true, 1});
  EXPECT_EQ(r.size(), 8u);
  EXPECT_EQ(r.of(7).size(), 1u);
}

}  // namespace
}  // namespace pb
