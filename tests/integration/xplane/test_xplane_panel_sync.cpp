// The real `panelbridge run` and the fake X-Plane: the sim learns where every lever of the
// panel is at every boundary, though DREF goes out only on change (a lever at rest sends one
// sample, ever): when X-Plane appears after the lever's sample, after X-Plane restarts, after
// a reload. Commands are never replayed. Sim datarefs are unknown (their gauges parked) until
// their first answer.
#include <algorithm>

#include "support/child_process.hpp"
#include "support/recording_check.hpp"
#include "xplane_panel_fixture.hpp"

namespace pb::test::xp {
namespace {

using xplane::testing::FakeOptions;
using xplane::testing::FakeXPlane;

const std::string kThrottle = "sim/cockpit2/engine/actuators/throttle_ratio[0]";

std::uint16_t free_udp_port() {
  boost::asio::io_context io;
  boost::asio::ip::udp::socket s(io, boost::asio::ip::udp::endpoint(boost::asio::ip::udp::v4(), 0));
  return s.local_endpoint().port();
}

// A throttle at rest (one sample at start, never another), a command button pressed once, and
// the airspeed gauge from the sim. X-Plane is found by its beacon on `beacon_port`.
std::string panel(std::uint16_t beacon_port, const std::string& extra_input = "") {
  return "panel: sync\n"
         "sim:\n"
         "  xplane: { host: auto, beacon_port: " + std::to_string(beacon_port) + ", rate_hz: 30, stale_after: 1 }\n"
         "devices:\n"
         "  quadrant: { driver: sim, channels: { lever: { generate: constant, value: 400 }, "
         "toga: { generate: steps, steps: [[0, 0], [0.3, 1], [0.4, 0]] } } }\n"
         "  gauges: { driver: sim, outputs: [servo.asi] }\n"
         "inputs:\n"
         "  - { from: quadrant/lever, to: \"" + kThrottle + "\", calibrate: [[0, 0], [1000, 1]] }\n"
         "  - { from: quadrant/toga, command: sim/engines/TOGA_power }\n" + extra_input +
         "outputs:\n"
         "  - { from: \"" + kAirspeed + "\", to: gauges/servo.asi, calibrate: [[0, 1000], [200, 2000]], park: 0 }\n";
}

std::size_t throttle_drefs(const FakeXPlane& sim) {
  const auto d = sim.drefs();
  return static_cast<std::size_t>(std::count_if(d.begin(), d.end(), [](const auto& x) {
    return x.dataref == kThrottle && x.value == 0.4f;
  }));
}

struct Daemon {
  Workdir w;
  fs::path out = w.dir / "out.jsonl";
  std::unique_ptr<ChildProcess> p;
  explicit Daemon(const std::string& yaml) {
    auto cfg = w.write("p.yaml", yaml);
    p = std::make_unique<ChildProcess>(
        std::vector<std::string>{panelbridge_binary(), "run", "--config", cfg.string(), "--record", out.string()});
  }
  void stop() {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(), 0) << p->err();
    EXPECT_EQ(recording::describe(recording::check_recording_file(out.string())), "") << out;
  }
};

TEST(XPlanePanelSync, ALeverAtRestReachesAnXPlaneThatAppearsAfterItsOnlySample) {
  FakeOptions o;
  o.beacon_port = free_udp_port();
  FakeXPlane sim(o);
  sim.pause_beacons(true);  // X-Plane is not there yet
  Daemon r(panel(o.beacon_port));
  std::this_thread::sleep_for(800ms);  // the lever's one sample is long gone (and TOGA pressed)
  EXPECT_EQ(throttle_drefs(sim), 0u);
  sim.pause_beacons(false);  // X-Plane starts
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) >= 1; })) << r.p->err();
  EXPECT_TRUE(sim.commands().empty()) << "a command pressed while X-Plane was away is not replayed";
  r.stop();
}

TEST(XPlanePanelSync, ARestartedXPlaneLearnsTheLeverAgainAndNoCommandIsReplayed) {
  FakeOptions o;
  o.beacon_port = free_udp_port();
  FakeXPlane sim(o);
  sim.set_value(kAirspeed, 100.0f);
  Daemon r(panel(o.beacon_port));
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) >= 1 && sim.commands().size() == 1; })) << r.p->err();
  std::this_thread::sleep_for(300ms);
  const auto before = throttle_drefs(sim);
  sim.restart();  // forgets everything; its next beacon says so
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) > before; })) << r.p->err();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(sim.commands().size(), 1u) << "the TOGA press is sent once, never again";
  r.stop();
}

TEST(XPlanePanelSync, AReloadSendsTheLeverAgain) {
  FakeOptions o;
  o.beacon_port = free_udp_port();
  FakeXPlane sim(o);
  Daemon r(panel(o.beacon_port));
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) >= 1; })) << r.p->err();
  std::this_thread::sleep_for(300ms);
  const auto before = throttle_drefs(sim);
  r.p->signal(SIGHUP);
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) > before; })) << r.p->err();
  r.stop();
}

TEST(XPlanePanelSync, AGaugeParksUntilItsDatarefsFirstAnswer) {
  FakeOptions o;
  o.beacon_port = free_udp_port();
  FakeXPlane sim(o);
  sim.set_value(kAirspeed, 100.0f);
  sim.pause_data(true);  // subscribed, but no answer yet
  Daemon r(panel(o.beacon_port));
  ASSERT_TRUE(wait_until([&] { return !sim.subscriptions().empty(); })) << r.p->err();
  std::this_thread::sleep_for(500ms);
  sim.pause_data(false);
  std::this_thread::sleep_for(500ms);
  r.stop();
  auto asi = read_records(r.out, "servo.asi");
  ASSERT_GE(asi.size(), 3u) << values_text(asi);
  EXPECT_EQ(asi[0].value, 1000.0) << "park, not a value nobody sent";
  EXPECT_EQ(asi[1].value, 1500.0) << values_text(asi);
  EXPECT_EQ(asi.back().value, 1000.0);
}

}  // namespace
}  // namespace pb::test::xp
