// The X-Plane fast path allocates nothing (issue 16): from the socket read of an RREF packet
// through the link, the bus, the engine and the output chains to the device write, over many
// packets. The fake X-Plane sends from its own thread; the panel's loop runs on this one, and
// only this thread's operator new is counted (the fake's sends allocate, the daemon must not).
// Its own program, since it replaces operator new for the whole program.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "daemon/runtime/panel_runtime.hpp"
#include "daemon/host/xplane_bridge.hpp"
#include "drivers/sim/output_recorder.hpp"
#include "fake_xplane.hpp"
#include "support/count_allocations.hpp"
#include "support/needle_panel.hpp"

namespace pb::daemon {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// n datarefs -> n animations (a rotation and a show/hide) -> n needles and a lamp.
std::string panel(int n, std::uint16_t port) {
  return "panel: t\nsim:\n  xplane: { host: 127.0.0.1, port: " + std::to_string(port) +
         ", rate_hz: 100 }\ndevices:\n  gauges: { driver: sim }\nanimations:\n" +
         test::needles::animations(n, 100000, "sim/t/v", "ANIM_hide 0 0.5 sim/t/v[0]\\n") + "outputs:\n" +
         test::needles::servo_outputs(n) + "  - { from: a0.visible, to: gauges/lamp.0 }\n";
}

TEST(XPlaneNoAllocation, PacketsFromTheSocketToTheDeviceWriteAllocateNothing) {
  constexpr int n = 200;  // two packets a frame (183 pairs fit one)
  xplane::testing::FakeOptions fo;
  fo.frame_hz = 100;
  fo.sequence_values = true;  // every value of packet k is k: every packet changes every needle
  xplane::testing::FakeXPlane sim(fo);

  const fs::path file = fs::temp_directory_path() / ("pb-xp-noalloc-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << panel(n, sim.port());
  Diagnostics diags;
  auto cfg = config::load_panel(file.string(), diags);
  fs::remove(file);
  ASSERT_TRUE(cfg) << diags.format();
  bool invalid = false;
  auto xcfg = xplane::read_xplane_section(*cfg, diags, &invalid);
  ASSERT_TRUE(xcfg) << diags.format();

  boost::asio::io_context loop;
  auto recorder = std::make_shared<sim::OutputRecorder>();
  recorder->keep_in_memory(false);  // a real panel's recorder keeps nothing
  PanelRuntime::Options ro;
  ro.epoch = Clock::now();
  ro.recorder = recorder;
  ro.sim_link = true;
  auto rt = PanelRuntime::build(*cfg, loop, ro, diags);
  ASSERT_TRUE(rt) << diags.format();
  XPlaneBridge bridge(loop, *xcfg);
  rt->start();
  ASSERT_FALSE(bridge.start());
  bridge.attach(*rt);

  auto writes = [&] { return rt->device("gauges")->counters().writes_out; };
  // Warm up: every subscription in, values flowing, every vector at its working size.
  const auto warm_end = Clock::now() + 30s;
  while ((sim.subscriptions().size() < std::size_t{n} || writes() < 20u * n) && Clock::now() < warm_end)
    loop.run_for(10ms);
  ASSERT_EQ(sim.subscriptions().size(), std::size_t{n}) << "the subscriptions did not reach the fake X-Plane";
  for (int i = 0; i < 50; ++i) loop.run_for(10ms);  // and half a second more

  const auto values_before = bridge.link().counters().values_in;
  const auto writes_before = writes();
  // 200 frames (400 packets, 40,000 values), however slowly a loaded machine delivers them.
  const std::uint64_t wanted = 200u * n;
  const auto count_end = Clock::now() + 60s;
  pb::test::allocations::start();
  while (bridge.link().counters().values_in - values_before < wanted && Clock::now() < count_end)
    loop.run_for(10ms);
  const long allocated = pb::test::allocations::stop();
  const auto values = bridge.link().counters().values_in - values_before;
  EXPECT_EQ(allocated, 0) << "allocations on the X-Plane fast path over " << values << " values";
  EXPECT_GE(values, wanted) << "the packets arrived";
  EXPECT_GT(writes() - writes_before, 100u * n) << "the needles were written";

  rt->stop();
  bridge.stop();
  loop.run_for(100ms);
}

}  // namespace
}  // namespace pb::daemon
