// The freshness model: unknown until measured, stale after an outage, fresh only by a new
// measurement (a value from before the outage never counts again).
#include "bus/freshness.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace pb {
namespace {

// Two ids (0 and 1) from one source: the source, for the outage and return.
FreshnessTable::SourceId one_source_for_two_ids(FreshnessTable& f) {
  f.resize(2);
  const auto s = f.add_source();
  f.assign(0, s);
  f.assign(1, s);
  return s;
}

TEST(Freshness, EveryDatarefStartsUnknown) {
  FreshnessTable f;
  f.resize(3);
  const auto s = f.add_source();
  f.assign(0, s);
  EXPECT_EQ(f.state(0), Freshness::unknown);
  EXPECT_EQ(f.state(1), Freshness::unknown);  // no source at all
  EXPECT_EQ(f.state(99), Freshness::unknown);  // beyond size
}

TEST(Freshness, AMeasurementMakesItFreshOnce) {
  FreshnessTable f;
  f.resize(1);
  f.assign(0, f.add_source());
  EXPECT_TRUE(f.measured(0));   // unknown -> fresh
  EXPECT_FALSE(f.measured(0));  // already fresh: no transition
  EXPECT_EQ(f.state(0), Freshness::fresh);
}

TEST(Freshness, AnOutageMakesFreshValuesStaleAndOnlyANewMeasurementRevivesThem) {
  FreshnessTable f;
  const auto s = one_source_for_two_ids(f);
  f.measured(0);
  EXPECT_TRUE(f.outage(s));  // something it fed was fresh
  EXPECT_EQ(f.state(0), Freshness::stale);
  EXPECT_EQ(f.state(1), Freshness::unknown);  // never measured: still unknown, not stale
  EXPECT_FALSE(f.outage(s));  // nothing fresh left: the second outage changes nothing visible
  EXPECT_EQ(f.state(0), Freshness::stale);
  EXPECT_TRUE(f.measured(0));  // a measurement after the outage
  EXPECT_EQ(f.state(0), Freshness::fresh);
}

TEST(Freshness, OutagesOfOneSourceDoNotTouchAnother) {
  FreshnessTable f;
  f.resize(2);
  const auto a = f.add_source(), b = f.add_source();
  f.assign(0, a);
  f.assign(1, b);
  f.measured(0);
  f.measured(1);
  f.outage(a);
  EXPECT_EQ(f.state(0), Freshness::stale);
  EXPECT_EQ(f.state(1), Freshness::fresh);
}

TEST(Freshness, AllFreshNeedsEveryIdAndAnEmptyListIsFresh) {
  FreshnessTable f;
  const auto s = one_source_for_two_ids(f);
  std::vector<DatarefId> both{0, 1};
  EXPECT_TRUE(f.all_fresh({}));
  f.measured(0);
  EXPECT_FALSE(f.all_fresh(both));
  f.measured(1);
  EXPECT_TRUE(f.all_fresh(both));
  f.outage(s);
  EXPECT_FALSE(f.all_fresh(both));
}

TEST(Freshness, ASourcelessMeasurementStaysFresh) {
  // What the panel holds itself (a toggle's state) has no outage.
  FreshnessTable f;
  f.resize(1);
  EXPECT_TRUE(f.measured(0));
  EXPECT_EQ(f.state(0), Freshness::fresh);
}

TEST(Freshness, ReassigningASourceForgetsTheOldMeasurement) {
  FreshnessTable f;
  f.resize(1);
  const auto a = f.add_source(), b = f.add_source();
  f.assign(0, a);
  f.measured(0);
  f.assign(0, b);
  EXPECT_EQ(f.state(0), Freshness::unknown);
  EXPECT_FALSE(f.outage(a));  // a no longer feeds anything fresh
}

TEST(Freshness, NamesOfTheStates) {
  EXPECT_STREQ(to_string(Freshness::unknown), "unknown");
  EXPECT_STREQ(to_string(Freshness::fresh), "fresh");
  EXPECT_STREQ(to_string(Freshness::stale), "stale");
}

}  // namespace
}  // namespace pb
