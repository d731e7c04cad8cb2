// ReadPacer: when a device that reports faster than it is worth waking for is drained.
#include "io/read_pacer.hpp"

#include <gtest/gtest.h>

namespace pb {
namespace {

TEST(ReadPacer, NoIntervalDrainsAtOnceAlways) {
  ReadPacer p(0);
  EXPECT_EQ(p.drain_at(1.0), 1.0);
  p.drained(1.0);
  EXPECT_EQ(p.drain_at(1.0001), 1.0001);
  ReadPacer negative(-0.5);  // a nonsense interval is no interval
  negative.drained(2.0);
  EXPECT_EQ(negative.drain_at(2.001), 2.001);
}

TEST(ReadPacer, TheFirstReportIsReadAtOnce) {
  ReadPacer p(0.010);
  EXPECT_EQ(p.drain_at(5.0), 5.0);
}

TEST(ReadPacer, AStreamWaitsForTheRestOfTheInterval) {
  ReadPacer p(0.010);
  p.drained(5.0);
  EXPECT_DOUBLE_EQ(p.drain_at(5.001), 5.010);  // a 1 kHz report 1 ms later: read with the others
  EXPECT_DOUBLE_EQ(p.drain_at(5.009), 5.010);
  p.drained(5.010);
  EXPECT_DOUBLE_EQ(p.drain_at(5.011), 5.020);
}

TEST(ReadPacer, AReportAfterAQuietSpellIsReadAtOnce) {
  ReadPacer p(0.010);
  p.drained(5.0);
  EXPECT_EQ(p.drain_at(5.010), 5.010);  // exactly an interval later
  EXPECT_EQ(p.drain_at(60.0), 60.0);    // a button after a quiet minute
}

TEST(ReadPacer, AClockThatSteppedBackDoesNotHoldTheReadBack) {
  ReadPacer p(0.010);
  p.drained(5.0);
  EXPECT_EQ(p.drain_at(4.0), 4.0);  // never "wait until 5.010" from 4.0
}

}  // namespace
}  // namespace pb
