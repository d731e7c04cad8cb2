// A PanelHost in a thread against the fake X-Plane: what the process tests cannot see from
// outside (the bus value, the runtime's sim state and parking), read on the loop thread.
#include <boost/asio/post.hpp>
#include <future>

#include "daemon/panel_host.hpp"
#include "drivers/sim/sim_driver.hpp"
#include "xplane_panel_fixture.hpp"

namespace pb::test::xp {
namespace {

using xplane::testing::FakeXPlane;

class HostThread {
 public:
  explicit HostThread(const fs::path& cfg) : host_({cfg.string(), std::nullopt, std::nullopt, {}, 0.25}) {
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

double bus_value(daemon::PanelRuntime& rt, const std::string& name) { return rt.bus().get(*rt.names().find(name)); }
double gauge(daemon::PanelRuntime& rt, const std::string& channel) {
  return static_cast<sim::SimDriver*>(rt.device("gauges"))->last_output(channel);
}

TEST(XPlanePanelHost, SimValueLandsOnTheBusAndTheGaugeIsWrittenCalibrated) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 120.0f);
  sim.set_value(kRpm, 1750.0f);
  Workdir w;
  HostThread host(w.write("p.yaml", panel_yaml(sim.port())));
  ASSERT_TRUE(wait_until([&] { return subscribed_names(sim) == kSimDatarefs; }));
  ASSERT_TRUE(wait_until([&] { return host.on_loop([](auto& rt) { return rt.status().sim_live; }); }));
  ASSERT_TRUE(wait_until([&] { return host.on_loop([](auto& rt) { return gauge(rt, "servo.asi") == asi_us(120); }); }));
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
  sim.set_value(kAirspeed, 120.0f);
  sim.set_value(kRpm, 1750.0f);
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

}  // namespace
}  // namespace pb::test::xp
