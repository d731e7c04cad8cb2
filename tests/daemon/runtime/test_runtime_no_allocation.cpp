// The fast path allocates nothing (issue 16): from a driver's batch of samples through the
// inputs, the bus, the engine, the output chains to the device write, over many turns of the
// loop. Counts the global operator new of this thread while batches flow; its own program,
// since it replaces operator new for the whole program.
#include <gtest/gtest.h>

#include "runtime_fixture.hpp"
#include "support/count_allocations.hpp"

namespace pb::daemon {
namespace {

using namespace std::chrono_literals;

std::string panel(int n) {
  std::string s = "panel: t\ndevices:\n  in:\n    driver: sim\n    channels:\n";
  for (int i = 0; i < n; ++i) s += "      ch." + std::to_string(i) + ": { generate: silent }\n";
  s += "      sw: { generate: silent }\n";
  s += "  gauges: { driver: sim }\ninputs:\n";
  for (int i = 0; i < n; ++i)
    s += "  - { from: in/ch." + std::to_string(i) + ", to: \"t/v[" + std::to_string(i) +
         "]\", calibrate: [[0, 0], [1023, 1]] }\n";
  s += "  - { from: in/sw, to: t/sw, mode: momentary }\n";
  s += "animations:\n";
  for (int i = 0; i < n; ++i)
    s += "  a" + std::to_string(i) + ": { anim: \"ANIM_begin\\nANIM_rotate 0 0 1 0 270 0 1 t/v[" +
         std::to_string(i) + "]\\nANIM_hide 0 0.5 t/sw\\nANIM_end\" }\n";
  s += "outputs:\n";
  for (int i = 0; i < n; ++i)
    s += "  - { from: a" + std::to_string(i) + ".rotation, to: gauges/servo." + std::to_string(i) +
         ", calibrate: [[0, 1000], [270, 2000]], limits: [900, 2100], park: 0 }\n";
  s += "  - { from: a0.visible, to: gauges/lamp.0 }\n";
  s += "  - { from: t/sw, to: gauges/lamp.1, threshold: 0.5 }\n";
  return s;
}

TEST_F(Fixture, ABatchThroughTheWholePanelAllocatesNothing) {
  constexpr int n = 16;
  recorder->keep_in_memory(false);  // a real panel's recorder keeps nothing
  build(panel(n));
  auto& in = sim("in");
  std::vector<sim::SimDriver::Injection> batch;
  for (int i = 0; i < n; ++i) batch.push_back({*in.input_channel("ch." + std::to_string(i)), 0});
  batch.push_back({*in.input_channel("sw"), 0});
  auto turn = [&](int round) {
    for (int i = 0; i < n; ++i) batch[static_cast<std::size_t>(i)].second = (round * 13 + i * 7) % 1024;
    batch.back().second = round % 2;
    in.inject(batch);
    loop.restart();
    loop.poll();  // what the batch posted (nothing should remain: it propagated at once)
  };
  for (int r = 0; r < 20; ++r) turn(r);  // warm up: every vector at its working size
  const auto writes_before = rt->device("gauges")->counters().writes_out;
  pb::test::allocations::start();
  for (int r = 20; r < 520; ++r) turn(r);
  const long allocated = pb::test::allocations::stop();
  EXPECT_EQ(allocated, 0) << "allocations on the fast path over 500 turns";
  EXPECT_GT(rt->device("gauges")->counters().writes_out, writes_before + 500 * n / 2) << "the path ran";
}

}  // namespace
}  // namespace pb::daemon
