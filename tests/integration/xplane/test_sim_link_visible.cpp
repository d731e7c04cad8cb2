// The X-Plane link as a newcomer sees it (the real binary against the fake X-Plane on
// 127.0.0.1): the log says what the link waits for, `monitor --sim` shows the link's state and
// the sim's values ("-" before the first one), and opens no device.

#include "support/child_process.hpp"
#include "support/private_network.hpp"
#include "support/skip_or_fail.hpp"
#include "support/text_count.hpp"
#include "xplane_panel_fixture.hpp"

namespace pb::test::xp {
namespace {

using xplane::testing::FakeXPlane;

// The row of `name` in the last frame of a monitor's output.
std::string last_row(const std::string& out, const std::string& name) {
  const auto at = out.rfind("\n  " + name + " ");
  if (at == std::string::npos) return {};
  return out.substr(at + 1, out.find('\n', at + 1) - at - 1);
}

TEST(SimLinkVisible, RunWithoutXPlaneSaysOnceWhatTheLinkWaitsFor) {
  Workdir w;
  const auto port = free_udp_port();
  const auto cfg = w.write("p.yaml", panel_yaml(port));
  ChildProcess p({panelbridge_binary(), "run", "--config", cfg.string(), "--duration", "1"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const std::string line = "[xp] X-Plane link: waiting for answers from 127.0.0.1:" + std::to_string(port) + "\n";
  EXPECT_EQ(count_of(p.err(), line), 1u) << p.err();
  EXPECT_EQ(count_of(p.err(), "still waiting"), 0u) << "the next reminder is 30 s later\n" << p.err();
}

TEST(SimLinkVisible, MonitorSimShowsTheLinkLiveAndTheSimsValuesAndOpensNoDevice) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 80.0f);
  sim.set_value(kRpm, 1750.0f);
  Workdir w;
  const auto cfg = w.write("p.yaml", panel_yaml(sim.port()));
  ChildProcess p({panelbridge_binary(), "monitor", "--config", cfg.string(), "--sim", "--duration", "5"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto out = p.out();
  const std::string at = "127.0.0.1:" + std::to_string(sim.port());
  EXPECT_NE(out.rfind("\nX-PLANE   live (" + at + ")\n"), std::string::npos) << out;
  EXPECT_EQ(last_row(out, kAirspeed).substr(last_row(out, kAirspeed).size() - 8), " 80.0000") << out;
  EXPECT_EQ(last_row(out, kRpm).substr(last_row(out, kRpm).size() - 10), " 1750.0000") << out;
  EXPECT_EQ(last_row(out, kLanding), "") << "a local dataref is not the sim's\n" << out;
  EXPECT_EQ(p.err().find("device "), std::string::npos) << "no device opened\n" << p.err();
}

TEST(SimLinkVisible, MonitorSimWithoutXPlaneShowsDashesNotZeros) {
  Workdir w;
  const auto port = free_udp_port();
  const auto cfg = w.write("p.yaml", panel_yaml(port));
  ChildProcess p({panelbridge_binary(), "monitor", "--config", cfg.string(), "--sim", "--duration", "0.5"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto out = p.out();
  EXPECT_NE(out.find("\nX-PLANE   waiting for answers from 127.0.0.1:" + std::to_string(port) + "\n"), std::string::npos)
      << out;
  const auto row = last_row(out, kAirspeed);
  ASSERT_FALSE(row.empty()) << out;
  EXPECT_EQ(row.back(), '-') << row;
  EXPECT_EQ(out.find("0.0000"), std::string::npos) << out;
}

TEST(SimLinkVisible, MonitorSimMarksValuesStaleWhenTheSimGoesSilent) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 80.0f);
  Workdir w;
  const auto cfg = w.write("p.yaml", panel_yaml(sim.port()));  // stale_after: 1
  ChildProcess p({panelbridge_binary(), "monitor", "--config", cfg.string(), "--sim", "--duration", "8"});
  // Off a terminal a line a second says the link's state; the whole table comes at the end.
  ASSERT_TRUE(wait_until([&] { return p.out().find("| X-PLANE live (") != std::string::npos; })) << p.out();
  sim.pause_data(true);
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto out = p.out();
  EXPECT_NE(out.rfind("\nX-PLANE   stale for "), std::string::npos) << out;
  EXPECT_EQ(last_row(out, kAirspeed).substr(last_row(out, kAirspeed).size() - 14), " 80.0000 stale") << out;
  EXPECT_NE(p.err().find("[xp] warning: X-Plane link stale: "), std::string::npos) << p.err();
}

// X-Plane at an address this machine has no route to (the test's own network namespace has
// only its loopback): every send fails at once. The monitor's X-PLANE line says what fails,
// the log says it once, with what to check.
TEST(SimLinkVisible, MonitorSimSaysWhenNothingCanBeSentToXPlane) {
  if (const auto why = enter_private_network(); !why.empty()) PB_SKIP_LOUDLY(why);
  Workdir w;
  std::string yaml = panel_yaml(49000);
  const auto at = yaml.find("host: 127.0.0.1");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 15, "host: 10.77.0.1");
  const auto cfg = w.write("p.yaml", yaml);
  ChildProcess p({panelbridge_binary(), "monitor", "--config", cfg.string(), "--sim", "--duration", "1.5"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const std::string failing = "cannot send to X-Plane at 10.77.0.1:49000: Network is unreachable";
  EXPECT_NE(p.out().rfind("\nX-PLANE   waiting for answers from 10.77.0.1:49000; " + failing + "\n"), std::string::npos)
      << p.out();
  EXPECT_EQ(count_of(p.err(), "warning: X-Plane link: " + failing + "; check sim: xplane: host and port"), 1u) << p.err();
}

}  // namespace
}  // namespace pb::test::xp
