// The output guarantee at every boundary (README "What a needle shows"): an output shows its
// park value until every value it depends on has been measured since the last outage, and then
// moves only by its own slew. Start, outage and return, reload, stop, the sim link.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "runtime_fixture.hpp"

namespace pb::daemon {
namespace {

using namespace std::chrono_literals;

// rpm -> a needle with park (servo.0) and one without (servo.1); `silent` channels report
// nothing until a sample is given (a joystick at rest).
const std::string kPanel =
    engine_panel("silent", "", "  - { from: sim/oil, to: gauges/servo.1, calibrate: [[0, 1000], [100, 2000]] }\n");

std::string panel_with(const std::string& extra) {
  std::string p = kPanel;
  return p.replace(p.find("%SLEW%"), 6, extra);
}

std::vector<double> values(const std::vector<sim::Record>& w) {
  std::vector<double> v;
  for (const auto& r : w)
    if (!r.released) v.push_back(r.value);
  return v;
}

TEST_F(Fixture, AtStartOnlyParkIsWrittenAndAnOutputWithoutParkWritesNothing) {
  build(kPanel);
  spin(50ms);
  EXPECT_EQ(values(writes("servo.0")), std::vector<double>{1000.0}) << "the park value, nothing measured yet";
  EXPECT_TRUE(writes("servo.1").empty()) << "no park: nothing is written before a measurement (not 0)";
  EXPECT_EQ(rt->freshness(*rt->names().find("sim/oil")), Freshness::unknown);
  sim("engine").inject("oil", 50);
  sim("engine").inject("rpm", 1750);
  spin(20ms);
  EXPECT_EQ(values(writes("servo.1")), std::vector<double>{1500.0});
  EXPECT_EQ(values(writes("servo.0")), (std::vector<double>{1000.0, 1500.0}));
  EXPECT_EQ(rt->freshness(*rt->names().find("sim/oil")), Freshness::fresh);
  EXPECT_EQ(guarantee(), "");
}

TEST_F(Fixture, AfterAnOutageOnlyAValueMeasuredAfterItLeavesPark) {
  build(kPanel);
  sim("engine").inject("rpm", 1750);
  spin(20ms);
  sim("engine").report_stale("rpm");  // a CAN signal past its timeout
  spin(20ms);
  EXPECT_EQ(rt->freshness(*rt->names().find("sim/rpm[0]")), Freshness::stale);
  EXPECT_EQ(values(writes("servo.0")).back(), 1000.0);
  sim("engine").inject("rpm", 3500);  // the first value after the outage
  spin(20ms);
  // 1000 (start), 1500, 1000 (park), 2000: never the old 1500 again on the way out of park.
  EXPECT_EQ(values(writes("servo.0")), (std::vector<double>{1000.0, 1500.0, 1000.0, 2000.0}));
  EXPECT_EQ(guarantee(), "");
}

TEST_F(Fixture, AnOutputWithoutParkHoldsThroughAnOutageAndAtStop) {
  build(kPanel);
  sim("engine").inject("oil", 50);
  spin(20ms);
  ASSERT_EQ(values(writes("servo.1")), std::vector<double>{1500.0});
  sim("engine").report_stale("oil");
  spin(20ms);
  EXPECT_EQ(values(writes("servo.1")), std::vector<double>{1500.0}) << "held where it is: not 0";
  sim("engine").inject("oil", 50);  // fresh again, same value: nothing new to write
  spin(20ms);
  sim("engine").inject("oil", 60);
  spin(20ms);
  rt->stop();
  EXPECT_EQ(values(writes("servo.1")), (std::vector<double>{1500.0, 1600.0})) << "it holds at stop too";
  EXPECT_EQ(guarantee(), "");
}

TEST_F(Fixture, ADeviceBackWithoutASampleKeepsItsOutputsParked) {
  // The device reports online again but has measured nothing yet: the old value is not shown.
  build(rpm_needle_panel(
      "{ driver: sim, channels: { rpm: { generate: silent } }, faults: [ { kind: dropout, at: 0.15, duration: 0.1 } ] }"));
  sim("engine").inject("rpm", 1750);
  spin(20ms);
  ASSERT_EQ(values(writes("servo.0")).back(), 1500.0);
  while (rt->now() < 0.4) spin(20ms);  // through the dropout and back
  EXPECT_NE(rt->status().line().find("devices 2/2 online"), std::string::npos) << rt->status().line();
  EXPECT_EQ(values(writes("servo.0")).back(), 1000.0) << "online, but nothing measured since the outage";
  sim("engine").inject("rpm", 1750);  // the same value, measured again
  spin(20ms);
  EXPECT_EQ(values(writes("servo.0")).back(), 1500.0);
  EXPECT_EQ(guarantee(), "");
}

TEST_F(Fixture, LeavingParkSlewsFromParkAndParkingSlewsToPark) {
  build(kPanel, ", slew: 270");  // 270 deg/s: 1000 us/s through the table
  sim("engine").inject("rpm", 3500);
  spin(300ms);
  sim("engine").report_stale("rpm");
  spin(300ms);
  sim("engine").inject("rpm", 3500);
  spin(300ms);
  const auto w = values(writes("servo.0"));
  ASSERT_GE(w.size(), 10u);
  EXPECT_EQ(w.front(), 1000.0);
  EXPECT_EQ(guarantee(), "") << "every step within the slew, park while stale";
}

// A turn preempted between its clock read and a device's write (ASan on a busy 2-core CI
// machine: a step of one slew stamped 2.75 ms closer than it was computed) is not a slew
// violation: writes are recorded at the moment the slew moved the output to. The observer
// sleeps on every other write of servo.0, so servo.1, written next in the same turn, is
// taken by its device late on every other turn.
TEST_F(Fixture, AWriteDelayedWithinItsTurnIsRecordedAtTheMomentItWasComputed) {
  const char* panel = R"(panel: t
devices:
  engine: { driver: sim, channels: { rpm: { generate: silent } } }
  gauges: { driver: sim }
inputs:
  - { from: engine/rpm, to: sim/rpm }
outputs:
  - { from: sim/rpm, to: gauges/servo.0, calibrate: [[0, 1000], [3000, 2000]], slew: 6000, park: 0 }
  - { from: sim/rpm, to: gauges/servo.1, calibrate: [[0, 1000], [3000, 2000]], slew: 6000, park: 0 }
)";
  int servo0_writes = 0;
  std::vector<double> taken;  // servo.1: when its device took each write
  recorder->set_observer([&](double t, const std::string&, const std::string& channel, double) {
    if (channel == "servo.1") taken.push_back(t);
    if (channel == "servo.0" && ++servo0_writes % 2 == 0) std::this_thread::sleep_for(6ms);
  });
  build(panel);
  sim("engine").inject("rpm", 3000);
  spin(800ms);  // 0.5 s of travel at 2000 us/s
  const auto w = writes("servo.1");
  ASSERT_GE(w.size(), 20u);
  ASSERT_EQ(taken.size(), w.size());
  // The device took some writes later than recorded: the delay is real, and not in the record.
  double most_late = 0;
  for (std::size_t i = 0; i < w.size(); ++i) most_late = std::max(most_late, taken[i] - w[i].t);
  EXPECT_GT(most_late, 0.005);
  EXPECT_EQ(values(w).back(), 2000.0);
  EXPECT_EQ(guarantee(), "") << "every recorded step within the slew";
}

TEST_F(Fixture, OnStaleHoldKeepsTheLastDeviceValue) {
  build(panel_with(", on_stale: hold"));
  sim("engine").inject("rpm", 1750);
  spin(20ms);
  sim("engine").report_stale("rpm");
  spin(20ms);
  EXPECT_EQ(values(writes("servo.0")), (std::vector<double>{1000.0, 1500.0}));
  sim("engine").inject("rpm", 3500);
  spin(20ms);
  EXPECT_EQ(values(writes("servo.0")).back(), 2000.0);
  EXPECT_EQ(guarantee(), "");
}

TEST_F(Fixture, ASelectorIsMeasuredOnlyWhenEveryPositionReported) {
  build(R"(panel: t
devices:
  sel: { driver: sim, channels: { p1: { generate: silent }, p2: { generate: silent }, p3: { generate: silent } } }
  gauges: { driver: sim }
inputs:
  - { positions: [sel/p1, sel/p2, sel/p3], values: [1, 2, 3], none: 0, to: sim/mags }
outputs:
  - { from: sim/mags, to: gauges/lamp.0, park: -1 }
)");
  const auto mags = *rt->names().find("sim/mags");
  sim("sel").inject("p2", 1);
  spin(20ms);
  EXPECT_EQ(rt->freshness(mags), Freshness::unknown) << "two positions have not said where they are";
  sim("sel").inject("p1", 0);
  sim("sel").inject("p3", 0);
  spin(20ms);
  EXPECT_EQ(rt->freshness(mags), Freshness::fresh);
  EXPECT_EQ(values(writes("lamp.0")), (std::vector<double>{-1.0, 2.0}));
  EXPECT_EQ(guarantee(), "");
}

TEST_F(Fixture, StopSlewsEveryOutputToParkAtItsOwnSlew) {
  build(kPanel, ", slew: 540");  // 2000 us/s
  sim("engine").inject("rpm", 3500);
  spin(700ms);
  ASSERT_EQ(values(writes("servo.0")).back(), 2000.0);
  bool done = false;
  const auto before = writes("servo.0").size();
  rt->begin_stop(2.0, [&] { done = true; });
  for (int i = 0; i < 200 && !done; ++i) spin(10ms);
  ASSERT_TRUE(done);
  const auto w = writes("servo.0");
  EXPECT_GT(w.size(), before + 10) << "it slewed to park: many steps, not one jump";
  EXPECT_EQ(w.back().value, 1000.0);
  EXPECT_GT(w.back().t - w[before].t, 0.3) << "1000 us at 2000 us/s takes half a second";
  rt->finish_stop();
  EXPECT_EQ(guarantee(), "");
}

TEST_F(Fixture, AStopBudgetTooShortForTheSlewEndsAtParkAtTheDeadline) {
  build(kPanel, ", slew: 27");  // 100 us/s: 10 s from 2000 to park
  sim("engine").inject("rpm", 3500);
  spin(20ms);
  bool done = false;
  rt->begin_stop(0.2, [&] { done = true; });
  for (int i = 0; i < 100 && !done; ++i) spin(10ms);
  ASSERT_TRUE(done);
  EXPECT_EQ(values(writes("servo.0")).back(), 1000.0) << "at park when the budget ran out";
  rt->finish_stop();
}

TEST_F(Fixture, AReloadedOutputHoldsWhereItWasUntilItsInputIsMeasured) {
  build(kPanel);
  sim("engine").inject("rpm", 1750);
  spin(20ms);
  auto next = handed_over(panel_with(""));
  ASSERT_TRUE(next);
  const auto before = writes("servo.0").size();
  rt = std::move(next);
  rt->start();
  spin(100ms);
  EXPECT_EQ(writes("servo.0").size(), before + 1) << "the position is rewritten as it is (1500), no park flicker";
  EXPECT_EQ(writes("servo.0").back().value, 1500.0);
  sim("engine").inject("rpm", 3500);
  spin(20ms);
  EXPECT_EQ(writes("servo.0").back().value, 2000.0);
}

TEST_F(Fixture, AReloadedOutputWhoseInputNeverComesParksAfterTheGrace) {
  build(kPanel);
  sim("engine").inject("rpm", 1750);
  spin(20ms);
  auto next = handed_over(panel_with(""));
  ASSERT_TRUE(next);
  rt = std::move(next);
  rt->start();
  const double started = rt->now();
  while (rt->now() < started + kReloadGrace + 0.2) spin(50ms);
  EXPECT_EQ(writes("servo.0").back().value, 1000.0) << "nothing measured within the grace: park";
}

// Stands in for the X-Plane link (the real one is tested in tests/integration/xplane).
struct RecordingLink : SimLink {
  std::vector<std::pair<std::string, double>> writes;
  void write_dataref(const std::string& name, double value) override { writes.emplace_back(name, value); }
  void send_command(const std::string&) override {}
};

const char* kSimPanel = R"(panel: t
devices:
  quadrant: { driver: sim, channels: { throttle: { generate: silent } } }
  gauges: { driver: sim }
inputs:
  - { from: quadrant/throttle, to: "sim/throttle[0]", calibrate: [[0, 0], [1000, 1]] }
outputs:
  - { from: sim/asi, to: gauges/servo.0, calibrate: [[0, 1000], [200, 2000]], park: 0 }
)";

TEST_F(Fixture, ALeverAtRestIsSentWhenTheLinkComesUpAndAfterARestart) {
  rt = make(kSimPanel, true);
  RecordingLink link;
  rt->set_sim_link(&link);
  rt->start();
  sim("quadrant").inject("throttle", 400);  // the one sample the lever ever sends
  spin(20ms);
  ASSERT_EQ(link.writes.size(), 1u);
  link.writes.clear();
  rt->on_sim_state(true, "X-Plane answering");  // the link comes up after the sample
  rt->send_local_state();
  ASSERT_EQ(link.writes.size(), 1u);
  EXPECT_EQ(link.writes[0], std::make_pair(std::string("sim/throttle[0]"), 0.4));
  rt->on_sim_state(false, "no data for 2 s");  // X-Plane restarts
  rt->on_sim_state(true, "X-Plane answering");
  rt->send_local_state();
  EXPECT_EQ(link.writes.size(), 2u) << "the restarted sim learns the lever's position again";
  rt->set_sim_link(nullptr);
}

TEST_F(Fixture, AnUnmeasuredOrStaleLocalValueIsNeverSent) {
  rt = make(kSimPanel, true);
  RecordingLink link;
  rt->set_sim_link(&link);
  rt->start();
  rt->send_local_state();
  EXPECT_TRUE(link.writes.empty()) << "the lever has not said where it is";
  sim("quadrant").inject("throttle", 400);
  spin(20ms);
  sim("quadrant").report_stale("throttle");
  spin(20ms);
  link.writes.clear();
  rt->send_local_state();
  EXPECT_TRUE(link.writes.empty()) << "stale: its last value is not the lever's position now";
  rt->set_sim_link(nullptr);
}

const char* kFollowPanel = R"(panel: t
devices:
  knobs: { driver: sim, channels: { light: { generate: none }, up: { generate: none }, down: { generate: none } } }
inputs:
  - { from: knobs/light, to: sim/landing, mode: toggle }
  - { encoder: { up: knobs/up, down: knobs/down, step: 1, min: 0, max: 359, wrap: true }, to: sim/heading }
)";

// The heading bug at 270 in the sim stays there when the link comes up (or X-Plane restarts):
// a toggle or an encoder has no position of its own to tell; only a press or a detent sends.
TEST_F(Fixture, AToggleAndAnEncoderThatFollowTheSimAreNotPushedWhenTheLinkComesUp) {
  rt = make(kFollowPanel, true);
  RecordingLink link;
  rt->set_sim_link(&link);
  rt->start();
  spin(20ms);
  rt->on_sim_state(true, "X-Plane answering");
  rt->send_local_state();
  EXPECT_TRUE(link.writes.empty()) << "nothing of the panel's idle state overwrites the sim's";
  rt->on_sim_value("sim/heading", 270);
  sim("knobs").inject("up", 1);
  spin(20ms);
  ASSERT_EQ(link.writes.size(), 1u);
  EXPECT_EQ(link.writes[0], std::make_pair(std::string("sim/heading"), 271.0)) << "a detent counts from the sim's 270";
  rt->on_sim_value("sim/heading", 271);  // the echo
  rt->on_sim_state(false, "no data for 2 s");  // X-Plane restarts with its own heading bug
  rt->on_sim_state(true, "X-Plane answering");
  rt->send_local_state();
  EXPECT_EQ(link.writes.size(), 1u) << "the restarted sim keeps its heading: the panel's 271 is not pushed over it";
  rt->on_sim_value("sim/heading", 90);
  sim("knobs").inject("up", 0);
  sim("knobs").inject("up", 1);
  spin(20ms);
  ASSERT_EQ(link.writes.size(), 2u);
  EXPECT_EQ(link.writes[1], std::make_pair(std::string("sim/heading"), 91.0)) << "the next detent counts from the sim's 90";
  rt->set_sim_link(nullptr);
}

TEST_F(Fixture, SimDatarefsAreUnknownUntilTheirFirstAnswerAndStaleAfterSilence) {
  rt = make(kSimPanel, true);
  rt->start();
  spin(20ms);
  const auto asi = *rt->names().find("sim/asi");
  EXPECT_EQ(rt->freshness(asi), Freshness::unknown);
  EXPECT_EQ(values(writes("servo.0")), std::vector<double>{1000.0});
  rt->on_sim_value("sim/asi", 100);
  rt->on_sim_state(true, "X-Plane answering");
  spin(20ms);
  EXPECT_EQ(rt->freshness(asi), Freshness::fresh);
  EXPECT_EQ(values(writes("servo.0")).back(), 1500.0);
  rt->on_sim_state(false, "no data for 2 s");
  spin(20ms);
  EXPECT_EQ(rt->freshness(asi), Freshness::stale);
  EXPECT_EQ(values(writes("servo.0")).back(), 1000.0);
  rt->on_sim_state(true, "X-Plane answering");  // live again, but this dataref has not come yet
  spin(20ms);
  EXPECT_EQ(values(writes("servo.0")).back(), 1000.0);
  rt->on_sim_value("sim/asi", 120);
  spin(20ms);
  EXPECT_EQ(values(writes("servo.0")).back(), 1600.0);
  EXPECT_EQ(guarantee(), "");
}

}  // namespace
}  // namespace pb::daemon
