// A PanelHost in a thread against the fake X-Plane: what the process tests cannot see from
// outside (the bus value, the runtime's sim state and parking), read on the loop thread.
#include <boost/asio/post.hpp>
#include <algorithm>
#include <future>

#include "daemon/host/panel_host.hpp"
#include "drivers/sim/sim_driver.hpp"
#include "xplane_panel_fixture.hpp"

namespace pb::test::xp {
namespace {

using xplane::testing::FakeXPlane;

class HostThread {
 public:
  explicit HostThread(const fs::path& cfg) : host_({cfg.string(), std::nullopt, std::nullopt, {}, 0.25, std::nullopt, true, {}}) {
    thread_ = std::thread([this] { rc_ = host_.run(); });
  }
  ~HostThread() { stop(); }
  // Runs f on the loop thread and returns its result (the runtime is only touched there).
  template <class F>
  auto on_loop(F f) -> decltype(f(std::declval<daemon::PanelRuntime&>())) {
    using R = decltype(f(std::declval<daemon::PanelRuntime&>()));
    std::promise<R> done;
    auto fut = done.get_future();
    boost::asio::post(host_.loop(), [&] { done.set_value(f(*host_.runtime())); });
    if (fut.wait_for(10s) != std::future_status::ready) {
      ADD_FAILURE() << "the loop did not answer within 10 s";
      std::abort();  // the posted handler still refers to `done`
    }
    return fut.get();
  }
  // The host's STATUS= line, read on the loop thread.
  std::string status_line() {
    std::promise<std::string> done;
    auto fut = done.get_future();
    boost::asio::post(host_.loop(), [&] { done.set_value(host_.status_line()); });
    if (fut.wait_for(10s) != std::future_status::ready) {
      ADD_FAILURE() << "the loop did not answer within 10 s";
      std::abort();
    }
    return fut.get();
  }
  int stop() {
    if (thread_.joinable()) {
      boost::asio::post(host_.loop(), [this] { host_.request_stop("test"); });
      thread_.join();
    }
    return rc_;
  }

 private:
  daemon::PanelHost host_;
  std::thread thread_;
  int rc_ = -1;
};

// What to print when a wait fails on a busy machine: the daemon's view of the link and the
// fake's (what it was asked for, how much it sent), so the next reader sees which side stopped.
std::string diagnose(HostThread& host, const FakeXPlane& sim) {
  std::string out = "daemon: " + host.status_line() + "\nfake X-Plane: " + std::to_string(sim.data_packets_sent()) +
                    " data packets sent, subscriptions:";
  for (const auto& [index, sub] : sim.subscriptions())
    out += " [" + std::to_string(index) + "] " + sub.dataref + " @" + std::to_string(sub.freq) + " Hz";
  return out;
}

double bus_value(daemon::PanelRuntime& rt, const std::string& name) { return rt.bus().get(*rt.names().find(name)); }
double gauge(daemon::PanelRuntime& rt, const std::string& channel) {
  return static_cast<sim::SimDriver*>(rt.device("gauges"))->last_output(channel);
}

// The sim's values the gauges then show: 120 kt, 1750 RPM.
void in_cruise(FakeXPlane& sim) {
  sim.set_value(kAirspeed, 120.0f);
  sim.set_value(kRpm, 1750.0f);
}

TEST(XPlanePanelHost, SimValueLandsOnTheBusAndTheGaugeIsWrittenCalibrated) {
  FakeXPlane sim;
  in_cruise(sim);
  Workdir w;
  HostThread host(w.write("p.yaml", panel_yaml(sim.port())));
  ASSERT_TRUE(wait_until([&] { return subscribed_names(sim) == kSimDatarefs; })) << diagnose(host, sim);
  ASSERT_TRUE(wait_until([&] { return host.on_loop([](auto& rt) { return rt.status().sim_live; }); })) << diagnose(host, sim);
  // Both: the two subscriptions may reach the fake in different frames, so their first values
  // may come in different packets.
  ASSERT_TRUE(wait_until([&] {
    return host.on_loop([](auto& rt) { return gauge(rt, "servo.asi") == asi_us(120) && gauge(rt, "servo.rpm") == rpm_us(1750); });
  })) << diagnose(host, sim);
  EXPECT_EQ(host.on_loop([](auto& rt) { return bus_value(rt, kAirspeed); }), 120.0);
  EXPECT_EQ(host.on_loop([](auto& rt) { return bus_value(rt, kRpm); }), 1750.0);
  EXPECT_EQ(host.on_loop([](auto& rt) { return gauge(rt, "servo.rpm"); }), rpm_us(1750));
  const auto sims = host.on_loop([](auto& rt) { return rt.sim_datarefs(); });
  EXPECT_EQ(std::set<std::string>(sims.begin(), sims.end()), kSimDatarefs);
  // A new value from the sim follows.
  sim.set_value(kAirspeed, 40.0f);
  ASSERT_TRUE(wait_until([&] { return host.on_loop([](auto& rt) { return gauge(rt, "servo.asi") == asi_us(40); }); }));
  EXPECT_EQ(host.stop(), 0);
  EXPECT_TRUE(wait_until([&] { return sim.subscriptions().empty(); })) << "unsubscribed at stop";
}

TEST(XPlanePanelHost, StaleLinkParksSimOutputsAndHoldsTheHoldOnes) {
  FakeXPlane sim;
  in_cruise(sim);
  Workdir w;
  HostThread host(w.write("p.yaml", panel_yaml(sim.port())));
  ASSERT_TRUE(wait_until([&] { return host.on_loop([](auto& rt) { return gauge(rt, "servo.asi") == asi_us(120); }); }));
  sim.pause_data(true);
  ASSERT_TRUE(wait_until([&] { return !host.on_loop([](auto& rt) { return rt.status().sim_live; }); }));
  ASSERT_TRUE(wait_until([&] { return host.on_loop([](auto& rt) { return gauge(rt, "servo.asi") == asi_us(0); }); }));
  EXPECT_EQ(host.on_loop([](auto& rt) { return gauge(rt, "servo.rpm"); }), rpm_us(1750));  // on_stale: hold
  EXPECT_NE(host.on_loop([](auto& rt) { return rt.status().line(); }).find("sim stale"), std::string::npos);
  sim.set_value(kAirspeed, 80.0f);
  sim.pause_data(false);
  ASSERT_TRUE(wait_until([&] { return host.on_loop([](auto& rt) { return gauge(rt, "servo.asi") == asi_us(80); }); }));
  EXPECT_TRUE(host.on_loop([](auto& rt) { return rt.status().sim_live; }));
  EXPECT_EQ(host.stop(), 0);
}

// STATUS= says what the link waits for, then that it is live and where, then how long it has
// been stale (the words of daemon/sim_link_watch).
TEST(XPlanePanelHost, StatusShowsWaitingLiveAndStaleForNSeconds) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 120.0f);
  sim.pause_data(true);
  Workdir w;
  HostThread host(w.write("p.yaml", panel_yaml(sim.port())));
  const std::string at = "127.0.0.1:" + std::to_string(sim.port());
  EXPECT_NE(host.status_line().find(", X-Plane waiting for answers from " + at + ", last error: "), std::string::npos)
      << host.status_line();
  sim.pause_data(false);
  ASSERT_TRUE(wait_until([&] { return host.status_line().find(", X-Plane live (" + at + "), ") != std::string::npos; }))
      << host.status_line();
  sim.pause_data(true);
  ASSERT_TRUE(wait_until([&] { return host.status_line().find(", X-Plane stale for ") != std::string::npos; }))
      << host.status_line();
  EXPECT_NE(host.status_line().find(" s (no data from " + at + "), "), std::string::npos) << host.status_line();
  EXPECT_EQ(host.stop(), 0);
}

// The most common panel there is: a throttle quadrant, inputs only, reading nothing from the
// sim. The link still hears X-Plane (its own heartbeat subscription), goes live, says so in
// STATUS=, and sends the lever at rest (its one sample came before X-Plane answered).
TEST(XPlanePanelHost, AQuadrantOnlyPanelGoesLiveAndSendsItsRestingLever) {
  FakeXPlane sim;
  Workdir w;
  const std::string throttle = "sim/cockpit2/engine/actuators/throttle_ratio[0]";
  HostThread host(w.write("p.yaml", "panel: quadrant\n"
                                    "sim:\n  xplane: { host: 127.0.0.1, port: " + std::to_string(sim.port()) + " }\n"
                                    "devices:\n"
                                    "  quadrant: { driver: sim, channels: { axis.Z: { generate: constant, value: 256 } } }\n"
                                    "inputs:\n"
                                    "  - { from: quadrant/axis.Z, to: \"" + throttle + "\", calibrate: [[0, 0], [1024, 1]] }\n"));
  const std::string at = "127.0.0.1:" + std::to_string(sim.port());
  ASSERT_TRUE(wait_until([&] {
    const auto d = sim.drefs();
    return std::any_of(d.begin(), d.end(), [&](const auto& x) { return x.dataref == throttle && x.value == 0.25f; });
  })) << diagnose(host, sim);
  ASSERT_TRUE(wait_until([&] { return host.status_line().find(", X-Plane live (" + at + "), ") != std::string::npos; }))
      << host.status_line();
  EXPECT_EQ(host.status_line().find("stale"), std::string::npos) << host.status_line();
  EXPECT_EQ(host.stop(), 0);
}

// A toggle and an encoder hold state the sim may change too (a click in the 3-D cockpit): their
// datarefs are subscribed, the sim's value becomes the input's state (the next press flips
// from there, the next detent counts from there), and nothing is sent back for it.
std::string follow_yaml(std::uint16_t port) {
  return "panel: follow\n"
         "sim:\n"
         "  xplane: { host: 127.0.0.1, port: " + std::to_string(port) + ", rate_hz: 30, stale_after: 1 }\n"
         "devices:\n"
         "  panel: { driver: sim, channels: { landing: { generate: none }, up: { generate: none }, "
         "down: { generate: none } } }\n"
         "inputs:\n"
         "  - { from: panel/landing, to: " + kLanding + ", mode: toggle }\n"
         "  - { encoder: { up: panel/up, down: panel/down, step: 1, min: 0, max: 359, wrap: true }, "
         "to: sim/cockpit/autopilot/heading_mag }\n";
}

sim::SimDriver& panel_device(daemon::PanelRuntime& rt) { return *static_cast<sim::SimDriver*>(rt.device("panel")); }

TEST(XPlanePanelHost, ToggleAndEncoderFollowTheSimsValueAndDoNotEchoIt) {
  FakeXPlane sim;
  sim.set_value(kLanding, 0.0f);
  sim.set_value("sim/cockpit/autopilot/heading_mag", 0.0f);
  Workdir w;
  HostThread host(w.write("p.yaml", follow_yaml(sim.port())));
  const std::set<std::string> followed = {kLanding, "sim/cockpit/autopilot/heading_mag"};
  ASSERT_TRUE(wait_until([&] { return subscribed_names(sim) == followed; })) << "both followed datarefs subscribed\n"
                                                                            << diagnose(host, sim);
  const auto heading = "sim/cockpit/autopilot/heading_mag";
  // The sim moves them: a click on the landing-light switch, the heading bug dragged to 270.
  const auto drefs_before = sim.drefs().size();
  sim.set_value(kLanding, 1.0f);
  sim.set_value(heading, 270.0f);
  ASSERT_TRUE(wait_until([&] { return host.on_loop([&](auto& rt) { return bus_value(rt, heading) == 270.0; }); }))
      << "bus: " << host.on_loop([&](auto& rt) { return bus_value(rt, heading); }) << "\n" << diagnose(host, sim);
  ASSERT_TRUE(wait_until([&] { return host.on_loop([](auto& rt) { return bus_value(rt, kLanding) == 1.0; }); }))
      << diagnose(host, sim);
  std::this_thread::sleep_for(200ms);  // the test's subject: nothing is sent back in that time
  EXPECT_EQ(sim.drefs().size(), drefs_before) << "a value that came from the sim is not sent back";
  // One press of the toggle flips from the sim's 1 to 0; one detent up counts from 270.
  host.on_loop([](auto& rt) {
    panel_device(rt).inject("landing", 1);
    panel_device(rt).inject("up", 1);
    return 0;
  });
  ASSERT_TRUE(wait_until([&] {
    for (const auto& d : sim.drefs())
      if (d.dataref == heading && d.value == 271.0f) return true;
    return false;
  }));
  ASSERT_TRUE(wait_until([&] {
    auto d = sim.drefs();
    return !d.empty() && std::any_of(d.begin() + static_cast<long>(drefs_before), d.end(),
                                     [](const auto& x) { return x.dataref == kLanding && x.value == 0.0f; });
  }));
  // The sim's frames still carried the old values for a moment: they did not undo the press
  // (the test's subject: the state holds through that moment).
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(host.on_loop([](auto& rt) { return bus_value(rt, kLanding); }), 0.0);
  EXPECT_EQ(host.on_loop([&](auto& rt) { return bus_value(rt, heading); }), 271.0);
  EXPECT_EQ(host.stop(), 0);
}

}  // namespace
}  // namespace pb::test::xp
