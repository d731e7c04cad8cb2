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

TEST(DatarefReaders, AChangeWakesTheDirectOutputsAndTheTextsNotThoseThroughABlock) {
  DatarefReaders r;
  r.add(2, {Kind::output, false, 10});  // through a block: the engine wakes it
  r.add(2, {Kind::text, true, 0});
  r.add(2, {Kind::output, true, 11});
  r.add(2, {Kind::output, true, 11});  // again: once
  r.add(3, {Kind::output, false, 12});
  const auto woken = r.woken_by(2);
  ASSERT_EQ(woken.size(), 2u);
  EXPECT_EQ(woken[0], (Reader{Kind::text, true, 0}));
  EXPECT_EQ(woken[1], (Reader{Kind::output, true, 11}));
  EXPECT_TRUE(r.woken_by(3).empty()) << "read through a block only";
  EXPECT_EQ(r.of(3).size(), 1u) << "still its reader for freshness";
  EXPECT_TRUE(r.woken_by(99).empty()) << "beyond the index: nobody";
}

}  // namespace
}  // namespace pb
