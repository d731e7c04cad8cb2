// The fast path allocates nothing (issue 16): from a driver's batch of samples through the
// inputs, the bus, the engine, the output chains to the device write, over many turns of the
// loop. Counts the global operator new of this thread while batches flow; its own program,
// since it replaces operator new for the whole program.
#include <gtest/gtest.h>

#include "runtime_fixture.hpp"
#include "support/count_allocations.hpp"
#include "support/needle_panel.hpp"

namespace pb::daemon {
namespace {

using namespace std::chrono_literals;

std::string panel(int n) {
  namespace needles = test::needles;
  return "panel: t\ndevices:\n  in:\n    driver: sim\n    channels:\n" + needles::silent_channels(n) +
         "      sw: { generate: silent }\n"
         "  gauges: { driver: sim }\ninputs:\n" +
         needles::inputs(n, "t/v") + "  - { from: in/sw, to: t/sw, mode: momentary }\nanimations:\n" +
         needles::animations(n, 1, "t/v", "ANIM_hide 0 0.5 t/sw\\n") + "outputs:\n" +
         needles::servo_outputs(n, ", limits: [900, 2100]") +
         "  - { from: a0.visible, to: gauges/lamp.0 }\n"
         "  - { from: t/sw, to: gauges/lamp.1, threshold: 0.5 }\n";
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
