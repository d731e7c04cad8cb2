#include "bus/dataref_bus.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace pb {
namespace {

std::vector<DatarefId> changed(const DatarefBus& bus) { return {bus.changed().begin(), bus.changed().end()}; }

TEST(DatarefBus, UnsetAndOutOfRangeIdsReadZero) {
  DatarefBus bus(3);
  EXPECT_EQ(bus.get(0), 0.0);
  EXPECT_EQ(bus.get(2), 0.0);
  EXPECT_EQ(bus.get(1000), 0.0);
  EXPECT_EQ(bus.values().size(), 3u);
}

TEST(DatarefBus, SetRecordsChangeOnlyWhenValueDiffers) {
  DatarefBus bus(4);
  EXPECT_TRUE(bus.set(1, 2.5));
  EXPECT_EQ(bus.get(1), 2.5);
  bus.clear_changed();
  EXPECT_FALSE(bus.set(1, 2.5));
  EXPECT_TRUE(bus.changed().empty());
  EXPECT_FALSE(bus.set(2, 0.0));  // 0 is the initial value: no change
  EXPECT_TRUE(bus.changed().empty());
}

TEST(DatarefBus, ChangeSetHoldsEachIdOnceInFirstChangeOrder) {
  DatarefBus bus(5);
  bus.set(3, 1);
  bus.set(1, 1);
  bus.set(3, 2);
  bus.set(4, 1);
  bus.set(1, 5);
  EXPECT_EQ(changed(bus), (std::vector<DatarefId>{3, 1, 4}));
  bus.clear_changed();
  EXPECT_TRUE(bus.changed().empty());
  bus.set(1, 6);
  EXPECT_EQ(changed(bus), (std::vector<DatarefId>{1}));
}

TEST(DatarefBus, NegativeZeroIsStoredAsZeroAndIsNoChange) {
  DatarefBus bus(2);
  EXPECT_FALSE(bus.set(0, -0.0));
  EXPECT_FALSE(std::signbit(bus.get(0)));
  bus.set(0, 1.0);
  bus.clear_changed();
  EXPECT_TRUE(bus.set(0, -0.0));
  EXPECT_FALSE(std::signbit(bus.get(0)));
  bus.clear_changed();
  EXPECT_FALSE(bus.set(0, 0.0));
}

TEST(DatarefBus, NanIsRejectedAndCounted) {
  DatarefBus bus(2);
  bus.set(0, 4.0);
  bus.clear_changed();
  EXPECT_FALSE(bus.set(0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(bus.get(0), 4.0);
  EXPECT_TRUE(bus.changed().empty());
  EXPECT_EQ(bus.nan_rejected(), 1u);
}

TEST(DatarefBus, SetBeyondSizeGrows) {
  DatarefBus bus(1);
  EXPECT_TRUE(bus.set(7, 3.0));
  EXPECT_EQ(bus.size(), 8u);
  EXPECT_EQ(bus.get(7), 3.0);
  EXPECT_EQ(changed(bus), (std::vector<DatarefId>{7}));
}

TEST(DatarefBus, ResizeKeepsValuesAndPendingChanges) {
  DatarefBus bus(2);
  bus.set(1, 9.0);
  bus.resize(10);
  EXPECT_EQ(bus.get(1), 9.0);
  EXPECT_EQ(changed(bus), (std::vector<DatarefId>{1}));
  bus.resize(3);  // never shrinks
  EXPECT_EQ(bus.size(), 10u);
}

TEST(DatarefBus, ClaimWriterConflictNamesTheExistingWriter) {
  DatarefBus bus(3);
  EXPECT_EQ(bus.claim_writer(1, "input throttle (panel.yaml:12)"), std::nullopt);
  auto other = bus.claim_writer(1, "input lever (panel.yaml:30)");
  ASSERT_TRUE(other);
  EXPECT_EQ(*other, "input throttle (panel.yaml:12)");
  EXPECT_EQ(bus.writer_of(1), "input throttle (panel.yaml:12)");  // the first keeps it
  EXPECT_EQ(bus.writer_of(2), std::nullopt);
}

TEST(DatarefBus, ClaimBySameWriterTwiceIsFineAndReleaseFreesIt) {
  DatarefBus bus(3);
  EXPECT_EQ(bus.claim_writer(0, "a"), std::nullopt);
  EXPECT_EQ(bus.claim_writer(0, "a"), std::nullopt);
  bus.release_writer(0);
  EXPECT_EQ(bus.claim_writer(0, "b"), std::nullopt);
  EXPECT_EQ(bus.writer_of(0), "b");
}

}  // namespace
}  // namespace pb
