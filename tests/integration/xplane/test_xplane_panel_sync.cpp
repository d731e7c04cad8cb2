// The real `panelbridge run` and the fake X-Plane: the sim learns where every lever of the
// panel is at every boundary, though DREF goes out only on change (a lever at rest sends one
// sample, ever): when X-Plane appears after the lever's sample, after X-Plane restarts, after
// a reload. Commands are never replayed. Sim datarefs are unknown (their gauges parked) until
// their first answer.
#include <algorithm>

#include "support/child_process.hpp"
#include "support/private_network.hpp"
#include "support/skip_or_fail.hpp"
#include "support/text_count.hpp"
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

// The options of a master X-Plane that sends beacons, to a port of its own.
FakeOptions beaconing() {
  FakeOptions o;
  o.beacon_port = free_udp_port();
  return o;
}

// A throttle at rest (one sample at start, never another, unless `lever` says otherwise), a
// command button pressed once, and the airspeed gauge from the sim. X-Plane is found by its
// beacon on `beacon_port` (or at `where`, an xplane: section's host and port).
std::string panel_at(const std::string& where, const std::string& lever = "{ generate: constant, value: 400 }") {
  return "panel: sync\n"
         "sim:\n"
         "  xplane: { " + where + ", rate_hz: 30, stale_after: 1 }\n"
         "devices:\n"
         "  quadrant: { driver: sim, channels: { lever: " + lever + ", "
         "toga: { generate: steps, steps: [[0, 0], [0.3, 1], [0.4, 0]] } } }\n"
         "  gauges: { driver: sim, outputs: [servo.asi] }\n"
         "inputs:\n"
         "  - { from: quadrant/lever, to: \"" + kThrottle + "\", calibrate: [[0, 0], [1000, 1]] }\n"
         "  - { from: quadrant/toga, command: sim/engines/TOGA_power }\n"
         "outputs:\n"
         "  - { from: \"" + kAirspeed + "\", to: gauges/servo.asi, calibrate: [[0, 1000], [200, 2000]], park: 0 }\n";
}
std::string panel(std::uint16_t beacon_port) {
  return panel_at("host: auto, beacon_port: " + std::to_string(beacon_port));
}

std::size_t throttle_drefs(const FakeXPlane& sim, float value = 0.4f, std::size_t from = 0) {
  const auto d = sim.drefs();
  return static_cast<std::size_t>(std::count_if(d.begin() + static_cast<std::ptrdiff_t>(std::min(from, d.size())),
                                                d.end(), [&](const auto& x) {
    return x.dataref == kThrottle && x.value == value;
  }));
}

struct Daemon {
  Workdir w;
  fs::path out = w.dir / "out.jsonl";
  std::unique_ptr<ChildProcess> p;
  explicit Daemon(const std::string& yaml) {
    auto cfg = w.write("p.yaml", yaml);
    p = std::make_unique<ChildProcess>(run_recording(cfg.string(), out.string()));
  }
  void stop() {
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(), 0) << p->err();
    EXPECT_EQ(recording::describe(recording::check_recording_file(out.string())), "") << out;
  }
};

TEST(XPlanePanelSync, ALeverAtRestReachesAnXPlaneThatAppearsAfterItsOnlySample) {
  const FakeOptions o = beaconing();
  FakeXPlane sim(o);
  sim.pause_beacons(true);  // X-Plane is not there yet
  Daemon r(panel(o.beacon_port));
  // The scenario's timeline, on the devices' clock from their start: the lever's one sample at
  // 0 s and the TOGA press at 0.3 s are long gone when X-Plane appears 0.8 s later.
  ASSERT_TRUE(wait_until([&] { return r.p->err().find("device quadrant online") != std::string::npos; }))
      << r.p->err();
  std::this_thread::sleep_for(800ms);
  EXPECT_EQ(throttle_drefs(sim), 0u);
  sim.pause_beacons(false);  // X-Plane starts
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) >= 1; })) << r.p->err();
  EXPECT_TRUE(sim.commands().empty()) << "a command pressed while X-Plane was away is not replayed";
  r.stop();
}

TEST(XPlanePanelSync, ARestartedXPlaneLearnsTheLeverAgainAndNoCommandIsReplayed) {
  const FakeOptions o = beaconing();
  FakeXPlane sim(o);
  sim.set_value(kAirspeed, 100.0f);
  Daemon r(panel(o.beacon_port));
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) >= 1 && sim.commands().size() == 1; })) << r.p->err();
  std::this_thread::sleep_for(300ms);  // a late DREF of the first link is not counted as the resend
  const auto before = throttle_drefs(sim);
  sim.restart();  // forgets everything; its next beacon says so
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) > before; })) << r.p->err();
  std::this_thread::sleep_for(300ms);  // the test's subject: no command is replayed meanwhile
  EXPECT_EQ(sim.commands().size(), 1u) << "the TOGA press is sent once, never again";
  r.stop();
}

TEST(XPlanePanelSync, AReloadSendsTheLeverAgain) {
  const FakeOptions o = beaconing();
  FakeXPlane sim(o);
  Daemon r(panel(o.beacon_port));
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) >= 1; })) << r.p->err();
  std::this_thread::sleep_for(300ms);  // a late DREF before the reload is not counted as the resend
  const auto before = throttle_drefs(sim);
  r.p->signal(SIGHUP);
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) > before; })) << r.p->err();
  r.stop();
}

TEST(XPlanePanelSync, AGaugeParksUntilItsDatarefsFirstAnswer) {
  const FakeOptions o = beaconing();
  FakeXPlane sim(o);
  sim.set_value(kAirspeed, 100.0f);
  sim.pause_data(true);  // subscribed, but no answer yet
  Daemon r(panel(o.beacon_port));
  ASSERT_TRUE(wait_until([&] { return !sim.subscriptions().empty(); })) << r.p->err();
  std::this_thread::sleep_for(500ms);  // the test's subject: no answer for a while, the gauge stays parked
  sim.pause_data(false);
  ASSERT_TRUE(wait_until([&] {
    const auto asi = read_records(r.out, "servo.asi");
    return !asi.empty() && asi.back().value == 1500.0;
  })) << r.p->err();
  r.stop();
  auto asi = read_records(r.out, "servo.asi");
  ASSERT_GE(asi.size(), 3u) << values_text(asi);
  EXPECT_EQ(asi[0].value, 1000.0) << "park, not a value nobody sent";
  EXPECT_EQ(asi[1].value, 1500.0) << values_text(asi);
  EXPECT_EQ(asi.back().value, 1000.0);
}

// The two link-down tests' start: the daemon with X-Plane at `host`, the lever at 400 from the
// start and 700 at 4 s of the daemon's clock (inside the outage the test makes); returns at
// 2 s after t0, once X-Plane has the 400 and the gauge shows 100 kt (before the lever moves).
void start_with_lever_moving_at_4s(const FakeXPlane& sim, const std::string& host, std::unique_ptr<Daemon>& r,
                                   std::chrono::steady_clock::time_point& t0) {
  t0 = std::chrono::steady_clock::now();
  r = std::make_unique<Daemon>(panel_at("host: " + host + ", port: " + std::to_string(sim.port()),
                                        "{ generate: steps, steps: [[0, 400], [4, 700]] }"));
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim) >= 1 && !read_records(r->out, "servo.asi").empty() &&
                                      read_records(r->out, "servo.asi").back().value == 1500.0; }))
      << r->p->err();
  std::this_thread::sleep_until(t0 + 2s);
  ASSERT_LT(std::chrono::steady_clock::now() - t0, 3500ms) << "the link must go down before the lever moves at 4 s";
}

// The link dead both ways for 4 s (loopback down in a network of the test's own: every packet
// lost, the sockets open, X-Plane still holding the subscriptions), and the throttle moved in
// the middle of it: its DREF is lost on the way. The gauge parks once the link is stale, the
// daemon keeps running; when the link is back, the gauge slews back and X-Plane learns where
// the lever is now (a lever at rest sends no second sample: without a resend the sim would
// keep 0.4 for ever).
TEST(XPlanePanelSync, ALinkDeadBothWaysParksAndTheLinkBackSendsTheLeverMovedMeanwhile) {
  if (const auto why = enter_private_network(); !why.empty()) PB_SKIP_LOUDLY(why);
  FakeXPlane sim;
  sim.set_value(kAirspeed, 100.0f);
  std::unique_ptr<Daemon> daemon;
  std::chrono::steady_clock::time_point t0;
  ASSERT_NO_FATAL_FAILURE(start_with_lever_moving_at_4s(sim, "127.0.0.1", daemon, t0));
  Daemon& r = *daemon;
  ASSERT_EQ(set_loopback(false), "");
  // The scenario's timeline (the test's subject): the link is down from 2 s to 6 s, and the
  // lever moves at 4 s of the device's clock, inside the outage.
  std::this_thread::sleep_until(t0 + 6s);
  EXPECT_EQ(throttle_drefs(sim, 0.7f), 0u) << "nothing reached X-Plane while the link was down";
  const auto drefs_before = sim.drefs().size();
  ASSERT_EQ(set_loopback(true), "");
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim, 0.7f, drefs_before) >= 1; })) << r.p->err();
  ASSERT_TRUE(wait_until([&] { return read_records(r.out, "servo.asi").back().value == 1500.0; })) << r.p->err();
  r.stop();
  const auto asi = read_records(r.out, "servo.asi");
  const auto up = std::find_if(asi.begin(), asi.end(), [](const Rec& x) { return x.value == 1500.0; });
  const auto parked = std::find_if(up, asi.end(), [](const Rec& x) { return x.value == 1000.0; });
  ASSERT_NE(parked, asi.end()) << "parked while the link was down: " << values_text(asi);
  EXPECT_LT(parked->t, 6.0) << values_text(asi);
  EXPECT_TRUE(std::any_of(parked, asi.end(), [](const Rec& x) { return x.value == 1500.0; })) << values_text(asi);
  EXPECT_NE(r.p->err().find("X-Plane link stale"), std::string::npos) << r.p->err();
  EXPECT_EQ(throttle_drefs(sim, 0.4f, drefs_before), 0u) << "the old lever value is not sent again";
}

// The route to X-Plane gone (its address on an interface that went down: every send fails at
// once with "Network is unreachable"), the lever moved meanwhile, then the route back. The log
// says it once, naming the address, the reason and what to check (not once per packet: the
// retries fail too), and once when sending works again; X-Plane then learns the lever.
TEST(XPlanePanelSync, ARouteThatIsGoneIsSaidOnceAndTheLeverIsSentWhenItIsBack) {
  if (const auto why = enter_private_network(); !why.empty()) PB_SKIP_LOUDLY(why);
  const std::string address = "10.77.0.1";
  ASSERT_EQ(set_loopback_alias(address, true), "");
  FakeOptions o;
  o.address = address;
  FakeXPlane sim(o);
  sim.set_value(kAirspeed, 100.0f);
  std::unique_ptr<Daemon> daemon;
  std::chrono::steady_clock::time_point t0;
  ASSERT_NO_FATAL_FAILURE(start_with_lever_moving_at_4s(sim, address, daemon, t0));
  Daemon& r = *daemon;
  ASSERT_EQ(set_loopback_alias(address, false), "");
  const std::string failing = "X-Plane link: cannot send to X-Plane at " + address + ":" + std::to_string(sim.port()) +
                              ": Network is unreachable; check sim: xplane: host and port in the panel file";
  ASSERT_TRUE(wait_until([&] { return r.p->err().find(failing) != std::string::npos; })) << r.p->err();
  // The test's subject: the route stays gone until 7 s (stale at 1 s, resubscribing and failing
  // since, the lever moving at 4 s), and the failure is said once in all that time.
  std::this_thread::sleep_until(t0 + 7s);
  EXPECT_EQ(count_of(r.p->err(), "cannot send to X-Plane"), 1u) << r.p->err();
  const auto drefs_before = sim.drefs().size();
  ASSERT_EQ(set_loopback_alias(address, true), "");
  ASSERT_TRUE(wait_until([&] { return throttle_drefs(sim, 0.7f, drefs_before) >= 1; })) << r.p->err();
  ASSERT_TRUE(wait_until([&] { return read_records(r.out, "servo.asi").back().value == 1500.0; })) << r.p->err();
  EXPECT_EQ(count_of(r.p->err(), "X-Plane link: sending to X-Plane at " + address), 1u) << r.p->err();
  EXPECT_EQ(count_of(r.p->err(), "cannot send to X-Plane"), 1u) << r.p->err();
  r.stop();
  const auto asi = read_records(r.out, "servo.asi");
  const auto up = std::find_if(asi.begin(), asi.end(), [](const Rec& x) { return x.value == 1500.0; });
  EXPECT_TRUE(std::any_of(up, asi.end(), [](const Rec& x) { return x.value == 1000.0; }))
      << "parked while X-Plane could not be reached: " << values_text(asi);
}

}  // namespace
}  // namespace pb::test::xp
