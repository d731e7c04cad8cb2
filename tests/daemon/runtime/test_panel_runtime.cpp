// PanelRuntime in one process: sim devices, a real Asio loop, the recorder as the witness.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <cmath>
#include <map>
#include <thread>

#include "runtime_fixture.hpp"

namespace pb::daemon {
namespace {

using namespace std::chrono_literals;

const std::string kPanel = engine_panel(
    "none", "  oil: { anim: \"ANIM_begin\\nANIM_rotate 0 0 1 0 100 0 100 sim/oil\\nANIM_end\" }\n",
    "  - { from: oil.rotation, to: gauges/servo.1, calibrate: [[0, 1000], [100, 2000]], park: 0 }\n");

TEST_F(Fixture, SampleReachesItsOutputThroughEngineAndCalibration) {
  build(kPanel);
  sim("engine").inject("rpm", 1750);  // 135 degrees -> 1500 us
  spin(20ms);
  ASSERT_FALSE(writes("servo.0").empty());
  EXPECT_NEAR(writes("servo.0").back().value, 1500.0, 1e-9);
}

TEST_F(Fixture, OnlyOutputsReadingTheChangedDatarefAreWritten) {
  build(kPanel);
  const auto oil_before = writes("servo.1").size();
  sim("engine").inject("rpm", 3500);
  spin(20ms);
  EXPECT_NEAR(writes("servo.0").back().value, 2000.0, 1e-9);
  EXPECT_EQ(writes("servo.1").size(), oil_before);
}

TEST_F(Fixture, IdlePanelRunsNoHandlers) {
  build(kPanel);
  // Nothing changes, nothing settles: the loop has nothing to do (no polling, no fixed tick).
  EXPECT_EQ(spin(100ms), 0u);
}

TEST_F(Fixture, SlewLimitIsNeverExceeded) {
  build(kPanel, ", slew: 90");  // 90 deg/s = 333.3 us/s through the table
  sim("engine").inject("rpm", 3500);  // 270 degrees away: 3 s of travel
  spin(500ms);
  auto w = writes("servo.0");
  ASSERT_GE(w.size(), 10u);
  for (std::size_t i = 1; i < w.size(); ++i) {
    const double dt = w[i].t - w[i - 1].t;
    EXPECT_LE(std::abs(w[i].value - w[i - 1].value), 1000.0 / 270.0 * 90.0 * (dt + 0.002) + 1e-6) << i;
  }
  EXPECT_LT(w.back().value, 1300.0);  // still on its way after half a second
}

TEST_F(Fixture, StopWritesParkValuesLast) {
  build(kPanel);
  sim("engine").inject("rpm", 1750);
  sim("engine").inject("oil", 50);
  spin(20ms);
  rt->stop();
  EXPECT_NEAR(writes("servo.0").back().value, 1000.0, 1e-9);
  EXPECT_NEAR(writes("servo.1").back().value, 1000.0, 1e-9);
}

TEST_F(Fixture, HandoverCarriesPositionsSoTheNextPanelDoesNotJump) {
  build(kPanel, ", slew: 90");
  sim("engine").inject("rpm", 1750);
  spin(300ms);
  auto positions = rt->handover();
  ASSERT_EQ(positions.count("gauges/servo.0"), 1u);
  const double where = positions["gauges/servo.0"].from;
  EXPECT_GT(where, 10.0);
  EXPECT_LT(where, 135.0);
  // A new runtime for the same panel slews on from there instead of starting at park.
  Diagnostics diags;
  std::string text = kPanel;
  text.replace(text.find("%SLEW%"), 6, ", slew: 90");
  auto panel = config::load_panel_text(text, "t.yaml", diags);
  PanelRuntime::Options o;
  o.recorder = recorder;
  auto next = PanelRuntime::build(*panel, loop, o, diags);
  ASSERT_TRUE(next);
  next->adopt_positions(positions);
  const auto before = writes("servo.0").size();
  next->start();
  auto w = writes("servo.0");
  ASSERT_GT(w.size(), before);
  EXPECT_NEAR(w[before].value, 1000.0 + where * 1000.0 / 270.0, 1.0);
}

TEST_F(Fixture, StaleInputParksTheOutputsItFeedsUntilAFreshSample) {
  build(kPanel);
  sim("engine").inject("rpm", 1750);
  sim("engine").inject("oil", 50);
  spin(20ms);
  ASSERT_NEAR(writes("servo.0").back().value, 1500.0, 1e-9);
  const auto oil_writes = writes("servo.1").size();
  sim("engine").report_stale("rpm");  // e.g. a CAN signal past its timeout
  spin(20ms);
  EXPECT_NEAR(writes("servo.0").back().value, 1000.0, 1e-9);  // parked
  EXPECT_EQ(writes("servo.1").size(), oil_writes);             // the oil gauge is not touched
  sim("engine").inject("rpm", 1750);  // the same value, fresh again
  spin(20ms);
  EXPECT_NEAR(writes("servo.0").back().value, 1500.0, 1e-9);
}

// An outage that comes while an output is slewing turns it toward park at once: the settling
// timer, due before the propagation that parks it, must not take another step toward the
// value from before the outage (the checker caught one at the end of a sim dropout).
TEST_F(Fixture, AnOutageDuringASlewNeverStepsTowardTheOldTargetAgain) {
  build(kPanel, ", slew: 90");
  sim("engine").inject("rpm", 3500);
  spin(200ms);  // slewing up, the settling timer armed
  std::this_thread::sleep_for(20ms);  // the timer is due before the outage's propagation runs
  sim("engine").report_stale("rpm");
  const auto at_outage = writes("servo.0").back().value;
  const auto n = writes("servo.0").size();
  spin(100ms);
  auto w = writes("servo.0");
  ASSERT_GT(w.size(), n);
  double last = at_outage;
  for (std::size_t i = n; i < w.size(); ++i) {
    EXPECT_LE(w[i].value, last + 1e-9) << "a step away from park after the outage, write " << i << " t=" << w[i].t
                                       << " " << w[i - 1].value << " -> " << w[i].value << " (n " << n << ")";
    last = w[i].value;
  }
}

TEST_F(Fixture, DeviceDropoutParksItsOutputsThenTheyResume) {
  const std::string panel = rpm_needle_panel(
      "{ driver: sim, channels: { rpm: { generate: constant, value: 1750 } }, faults: [ { kind: dropout, at: 0.2, duration: 0.3 } ] }",
      " %SLEW%");
  build(panel);
  EXPECT_NEAR(writes("servo.0").back().value, 1500.0, 1e-9);
  spin(300ms);  // t ~ 0.32: inside the dropout
  EXPECT_NEAR(writes("servo.0").back().value, 1000.0, 1e-9);
  EXPECT_NE(rt->status().line().find("devices 1/2 online"), std::string::npos) << rt->status().line();
  spin(400ms);  // t ~ 0.72: back
  EXPECT_NEAR(writes("servo.0").back().value, 1500.0, 1e-9);
}

const char* kLampPanel = R"(panel: t
devices:
  engine: { driver: sim, channels: { volts: { generate: none }, rpm: { generate: none } } }
  gauges: { driver: sim }
inputs:
  - { from: engine/volts, to: sim/volts }
  - { from: engine/rpm, to: "sim/rpm[0]" }
animations:
  rpm: { anim: "ANIM_begin\nANIM_rotate 0 0 1 0 270 0 3500 sim/rpm[0]\nANIM_end" }
outputs:
  - { from: sim/volts, to: gauges/lamp.low_volts, threshold: 24, lit_when: below, hysteresis: 0.5 }
  - { from: rpm.rotation, to: gauges/servo.0, calibrate: [[0, 1000], [270, 2000]], park: 0, off_when_parked: true,
      off_delay: 0.1 }
)";

TEST_F(Fixture, ThresholdLightsALampBelowTheLevelWithHysteresis) {
  build(kLampPanel);
  auto lamp = [&] { return writes("lamp.low_volts").back().value; };
  sim("engine").inject("volts", 28);
  spin(20ms);
  EXPECT_EQ(lamp(), 0.0);
  sim("engine").inject("volts", 23.9);
  spin(20ms);
  EXPECT_EQ(lamp(), 1.0);
  sim("engine").inject("volts", 24.3);  // within the hysteresis: stays lit
  spin(20ms);
  EXPECT_EQ(lamp(), 1.0);
  sim("engine").inject("volts", 24.6);
  spin(20ms);
  EXPECT_EQ(lamp(), 0.0);
}

TEST_F(Fixture, OffWhenParkedReleasesTheChannelOffDelayAfterParkAndDrivesItAgainAfter) {
  build(kLampPanel);
  sim("engine").inject("rpm", 1750);
  spin(20ms);
  auto w = writes("servo.0");
  ASSERT_FALSE(w.empty());
  EXPECT_FALSE(w.back().released);
  EXPECT_NEAR(w.back().value, 1500.0, 1e-9);
  sim("engine").report_stale("rpm");  // parks: the park value is written at once...
  spin(20ms);
  w = writes("servo.0");
  EXPECT_FALSE(w.back().released) << "still driven: the servo is on its way to park";
  EXPECT_NEAR(w.back().value, 1000.0, 1e-9);
  spin(150ms);  // ...and released off_delay (0.1 s) later
  w = writes("servo.0");
  ASSERT_TRUE(w.back().released);
  EXPECT_GE(w.back().t - w[w.size() - 2].t, 0.1 - 1e-3);
  const auto n = w.size();
  spin(50ms);
  EXPECT_EQ(writes("servo.0").size(), n);  // released once, not again and again
  sim("engine").inject("rpm", 3500);  // fresh: driven again
  spin(20ms);
  w = writes("servo.0");
  EXPECT_FALSE(w.back().released);
  EXPECT_NEAR(w.back().value, 2000.0, 1e-9);
}

TEST_F(Fixture, FreshDataBeforeTheOffDelayCancelsTheRelease) {
  build(kLampPanel);
  sim("engine").inject("rpm", 1750);
  spin(20ms);
  sim("engine").report_stale("rpm");
  spin(30ms);
  sim("engine").inject("rpm", 1750);  // back within the 0.1 s
  spin(200ms);
  for (const auto& r : writes("servo.0")) EXPECT_FALSE(r.released);
  EXPECT_NEAR(writes("servo.0").back().value, 1500.0, 1e-9);
}

TEST_F(Fixture, StopParksThenReleasesAfterTheOffDelay) {
  build(kLampPanel);
  sim("engine").inject("rpm", 1750);
  spin(20ms);
  bool done = false;
  rt->begin_stop(2.0, [&] { done = true; });
  auto w = writes("servo.0");
  EXPECT_NEAR(w.back().value, 1000.0, 1e-9);  // no slew: at park at once
  EXPECT_FALSE(w.back().released);
  EXPECT_FALSE(done);  // still driven at park for off_delay (0.1 s)
  for (int i = 0; i < 100 && !done; ++i) spin(10ms);
  ASSERT_TRUE(done);
  w = writes("servo.0");
  EXPECT_TRUE(w.back().released);
  EXPECT_NEAR(w[w.size() - 2].value, 1000.0, 1e-9);
  rt->finish_stop();
}

TEST_F(Fixture, WithoutOffWhenParkedNothingIsReleased) {
  build(kPanel);
  sim("engine").inject("rpm", 1750);
  spin(20ms);
  rt->stop();
  for (const auto& r : recorder->records()) EXPECT_FALSE(r.released) << r.channel;
}

// A panel of one switch: panel/SWITCH -> sim/SWITCH, in `mode`.
std::string switch_panel(const std::string& name, const std::string& mode) {
  return "panel: t\ndevices:\n  panel: { driver: sim, channels: { " + name + ": { generate: none } } }\ninputs:\n  - { from: panel/" +
         name + ", to: sim/" + name + ", mode: " + mode + " }\n";
}

// Stands in for the X-Plane link (its real tests are in tests/integration/xplane): records
// what the runtime sends.
struct RecordingSimLink : SimLink {
  std::vector<std::pair<std::string, double>> writes;
  void write_dataref(const std::string& name, double value) override { writes.emplace_back(name, value); }
  void send_command(const std::string&) override {}
};

TEST_F(Fixture, AToggleFollowsTheSimAndAnOlderValueStillInFlightDoesNotUndoAPress) {
  build(switch_panel("landing", "toggle"));
  RecordingSimLink link;
  rt->set_sim_link(&link);
  EXPECT_EQ(rt->followed_datarefs(), std::vector<std::string>{"sim/landing"});
  auto value = [&] { return rt->bus().get(*rt->names().find("sim/landing")); };
  rt->on_sim_value("sim/landing", 1.0);  // clicked on in the 3-D cockpit
  EXPECT_EQ(value(), 1.0);
  EXPECT_TRUE(link.writes.empty()) << "what came from the sim is not sent back";
  sim("panel").inject("landing", 1);  // a press flips from the sim's value
  spin(20ms);
  ASSERT_EQ(link.writes.size(), 1u);
  EXPECT_EQ(link.writes[0].second, 0.0);
  rt->on_sim_value("sim/landing", 1.0);  // a frame sent before our DREF arrived
  EXPECT_EQ(value(), 0.0);
  rt->on_sim_value("sim/landing", 0.0);  // the echo
  rt->on_sim_value("sim/landing", 1.0);  // after the echo: a real change in the sim
  EXPECT_EQ(value(), 1.0);
  sim("panel").inject("landing", 0);
  sim("panel").inject("landing", 1);  // the next press flips from there
  spin(20ms);
  EXPECT_EQ(link.writes.back().second, 0.0);
  EXPECT_EQ(link.writes.size(), 2u);
  rt->set_sim_link(nullptr);
}

TEST_F(Fixture, AMomentaryButtonDoesNotFollowTheSim) {
  build(switch_panel("horn", "momentary"));
  EXPECT_TRUE(rt->followed_datarefs().empty());
  rt->on_sim_value("sim/horn", 1.0);
  EXPECT_EQ(rt->bus().get(*rt->names().find("sim/horn")), 0.0) << "the hardware's position wins";
}

TEST_F(Fixture, ADeviceMissingAtStartSaysWhyAtOnce) {
  // Drivers begin offline; the first report (still offline) is the reason and must not be
  // swallowed as "no change".
  build(R"(panel: t
devices:
  stick: { driver: hid, match: { vid: 0xdead, pid: 0xbeef } }
inputs:
  - { from: stick/axis.X, to: sim/x }
)");
  const auto s = rt->status();
  EXPECT_EQ(s.devices_online, 0u);
  EXPECT_NE(s.last_error.find("device stick offline: "), std::string::npos) << s.last_error;
}

TEST_F(Fixture, AFollowingToggleDoesNotOverwriteTheSimsStateWithItsIdleValueAtStart) {
  const std::string panel = R"(panel: t
devices:
  panel: { driver: sim, channels: { landing: { generate: none } } }
inputs:
  - { from: panel/landing, to: sim/landing, mode: toggle, on: 2, off: 1 }
)";
  Diagnostics diags;
  auto cfg = config::load_panel_text(panel, "t.yaml", diags);
  ASSERT_TRUE(cfg) << diags.format();
  PanelRuntime::Options o;
  o.recorder = recorder;
  o.sim_link = true;
  rt = PanelRuntime::build(*cfg, loop, o, diags);
  ASSERT_TRUE(rt) << diags.format();
  RecordingSimLink link;
  rt->set_sim_link(&link);  // the host connects the link before start()
  rt->start();
  // The driver's state report at start (released) comes before the sim's first packet.
  sim("panel").inject("landing", 0);
  spin(20ms);
  EXPECT_TRUE(link.writes.empty()) << "the released button's first report (off: 1) is not a state to send";
  rt->on_sim_value("sim/landing", 2.0);  // then the sim: the lights are on
  EXPECT_EQ(rt->bus().get(*rt->names().find("sim/landing")), 2.0);
  sim("panel").inject("landing", 1);  // a press flips from the sim's state
  spin(20ms);
  ASSERT_EQ(link.writes.size(), 1u);
  EXPECT_EQ(link.writes[0].second, 1.0);
  rt->set_sim_link(nullptr);
}

// A fault that leaves the device's state as it is (a short HID report, a refused Modbus
// address) is the status line's last error: it does not say "none" meanwhile.
TEST_F(Fixture, AFaultReportedByADriverIsTheStatusLinesLastError) {
  build(kPanel);
  EXPECT_NE(rt->status().line().find("last error: none"), std::string::npos) << rt->status().line();
  sim("engine").report_fault("input report 3 has 3 data bytes, the descriptor says 27: read zero-filled");
  EXPECT_EQ(rt->status().last_error,
            "device engine: input report 3 has 3 data bytes, the descriptor says 27: read zero-filled");
  EXPECT_NE(rt->status().line().find("last error: device engine: input report 3"), std::string::npos);
}

// What `monitor` reads: an input whose dataref was never measured is `unknown` in the view (a
// device away from the start), one measured is `fresh`, and `stale` after its outage.
TEST_F(Fixture, TheViewSaysWhichInputsWereNeverMeasured) {
  std::string text = kPanel;
  text.replace(text.find("oil: { generate: none } } }"), 27,
               "oil: { generate: none } }, faults: [{ kind: dropout, at: 0, duration: 1000 }] }");
  text.replace(text.find("  gauges: { driver: sim }"), 25,
               "  gauges: { driver: sim }\n  box: { driver: sim, channels: { flaps: { generate: constant, value: 2 } } }");
  text.replace(text.find("inputs:\n"), 8, "inputs:\n  - { from: box/flaps, to: sim/flaps }\n");
  build(text);
  spin(20ms);
  std::map<std::string, std::string> state;
  for (const auto& r : rt->view().inputs) state[r.label] = r.state;
  EXPECT_EQ(state["engine/rpm"], "unknown");  // its device was away from the start
  EXPECT_EQ(state["engine/oil"], "unknown");
  EXPECT_EQ(state["box/flaps"], "fresh");
  sim("box").report_stale("flaps");
  spin(20ms);
  for (const auto& r : rt->view().inputs) state[r.label] = r.state;
  EXPECT_EQ(state["box/flaps"], "stale");
}

}  // namespace
}  // namespace pb::daemon

namespace pb::daemon {
namespace {

// An .obj reads many datarefs; the panel uses those its outputs read and its inputs write. The
// view and the status count only those (the others would show as '-' for good).
TEST_F(Fixture, TheViewAndTheStatusCountOnlyTheDatarefsThePanelUses) {
  auto r = make(R"(panel: t
devices:
  engine: { driver: sim, channels: { rpm: { generate: constant, value: 1000 } } }
  gauges: { driver: sim }
inputs:
  - { from: engine/rpm, to: sim/rpm }
animations:
  rpm:
    anim: "ANIM_begin\nANIM_rotate 0 0 1 0 270 0 3500 sim/rpm\nANIM_end\nANIM_begin\nANIM_rotate 0 0 1 0 90 0 1 sim/other_a\nANIM_end\nANIM_begin\nANIM_show 1 1 sim/other_b\nANIM_end"
    block: { dataref: sim/rpm }
outputs:
  - { from: rpm.rotation, to: gauges/servo.0, calibrate: [[0, 1000], [270, 2000]], park: 0 }
)");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->names().size(), 3u);  // interned: the file's every dataref
  std::vector<std::string> shown;
  for (const auto& row : r->view().datarefs) shown.push_back(row.label);
  EXPECT_EQ(shown, std::vector<std::string>{"sim/rpm"});
  EXPECT_EQ(r->status().datarefs, 1u);
  EXPECT_NE(r->status().line().find(", 1 dataref,"), std::string::npos) << r->status().line();
}

}  // namespace
}  // namespace pb::daemon
