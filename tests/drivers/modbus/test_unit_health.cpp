// A unit's online/degraded/offline state, its backoff, and the device state from its units.
#include <gtest/gtest.h>

#include "drivers/modbus/unit_health.hpp"

namespace pb::modbus {
namespace {

using namespace std::chrono_literals;
using S = drivers::DeviceState;
using Clock = UnitHealth::Clock;
const Clock::time_point t0 = Clock::time_point(1000s);

HealthPolicy policy() { return {3, 100ms, 400ms}; }

TEST(UnitHealth, StartsOfflineButMayBeProbedAtOnce) {
  UnitHealth h(policy());
  EXPECT_EQ(h.state(), S::offline);
  EXPECT_TRUE(h.may_exchange(t0));
}

TEST(UnitHealth, AnsweringUnitIsOnline) {
  UnitHealth h(policy());
  h.on_success(0, t0);
  EXPECT_EQ(h.state(), S::online);
}

TEST(UnitHealth, AFewFailuresDegradeThenOfflineAfterTheLimit) {
  UnitHealth h(policy());
  h.on_success(0, t0);
  h.on_failure(t0);
  EXPECT_EQ(h.state(), S::degraded);
  EXPECT_TRUE(h.may_exchange(t0));
  h.on_failure(t0);
  EXPECT_EQ(h.state(), S::degraded);
  h.on_failure(t0);
  EXPECT_EQ(h.state(), S::offline);
  EXPECT_FALSE(h.may_exchange(t0 + 99ms));
  EXPECT_TRUE(h.may_exchange(t0 + 100ms));
}

TEST(UnitHealth, BackoffDoublesUpToTheMaximumAndResetsOnAnswer) {
  UnitHealth h(policy());
  h.on_failure(t0);  // never answered: offline, first backoff 100 ms
  EXPECT_EQ(h.retry_at(), t0 + 100ms);
  h.on_failure(t0 + 100ms);
  EXPECT_EQ(h.retry_at(), t0 + 300ms);
  h.on_failure(t0 + 300ms);
  EXPECT_EQ(h.retry_at(), t0 + 700ms);
  h.on_failure(t0 + 700ms);
  EXPECT_EQ(h.retry_at(), t0 + 1100ms);  // capped at 400 ms
  h.on_success(0, t0 + 1100ms);
  EXPECT_EQ(h.state(), S::online);
  h.on_failure(t0 + 2s);
  h.on_failure(t0 + 2s);
  h.on_failure(t0 + 2s);
  EXPECT_EQ(h.retry_at(), t0 + 2s + 100ms);
}

TEST(UnitHealth, ExceptionDegradesUntilThatRequestSucceeds) {
  UnitHealth h(policy());
  h.on_success(1, t0);
  h.on_exception(7, t0);
  EXPECT_EQ(h.state(), S::degraded);
  h.on_success(1, t0);
  EXPECT_EQ(h.state(), S::degraded);  // request 7 is still refused
  h.on_success(7, t0);
  EXPECT_EQ(h.state(), S::online);
}

TEST(UnitHealth, ExceptionsNeverMakeAUnitOffline) {
  UnitHealth h(policy());
  for (int i = 0; i < 10; ++i) h.on_exception(7, t0);
  EXPECT_EQ(h.state(), S::degraded);
  EXPECT_TRUE(h.may_exchange(t0));
}

TEST(UnitHealth, ResetAllowsAnImmediateProbe) {
  UnitHealth h(policy());
  h.on_failure(t0);
  EXPECT_FALSE(h.may_exchange(t0));
  h.reset();
  EXPECT_TRUE(h.may_exchange(t0));
  EXPECT_EQ(h.state(), S::offline);
}

TEST(CombineStates, BusDownIsOffline) { EXPECT_EQ(combine_states(false, {S::online}), S::offline); }
TEST(CombineStates, AllUnitsOnlineIsOnline) { EXPECT_EQ(combine_states(true, {S::online, S::online}), S::online); }
TEST(CombineStates, OneDeadUnitOfSeveralIsDegraded) {
  EXPECT_EQ(combine_states(true, {S::online, S::offline}), S::degraded);
}
TEST(CombineStates, EveryUnitDeadIsOffline) { EXPECT_EQ(combine_states(true, {S::offline, S::offline}), S::offline); }

}  // namespace
}  // namespace pb::modbus
