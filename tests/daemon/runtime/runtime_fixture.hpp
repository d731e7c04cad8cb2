#pragma once
// The runtime tests' fixture: a panel from text, sim devices, a real Asio loop, the recorder as
// the witness (its lines also feed tests/support/recording_check).
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <chrono>
#include <string>
#include <vector>

#include "daemon/runtime/panel_runtime.hpp"
#include "drivers/sim/sim_driver.hpp"
#include "support/recording_check.hpp"

namespace pb::daemon {

// The engine panel of the runtime tests: engine/rpm -> sim/rpm[0] -> the rpm needle on
// gauges/servo.0 (park 0; %SLEW% is where a test puts its slew), engine/oil -> sim/oil.
// `generate` is how the engine's channels report (none: only what a test injects; silent:
// nothing until a sample is given, a joystick at rest); `oil_animation` and `oil_output` are
// the oil gauge's lines ("" for no animation).
inline std::string engine_panel(const std::string& generate, const std::string& oil_animation,
                                const std::string& oil_output) {
  return "panel: t\n"
         "devices:\n"
         "  engine: { driver: sim, channels: { rpm: { generate: " + generate + " }, oil: { generate: " + generate +
         " } } }\n"
         "  gauges: { driver: sim }\n"
         "inputs:\n"
         "  - { from: engine/rpm, to: \"sim/rpm[0]\" }\n"
         "  - { from: engine/oil, to: sim/oil }\n"
         "animations:\n"
         "  rpm: { anim: \"ANIM_begin\\nANIM_rotate 0 0 1 0 270 0 3500 sim/rpm[0]\\nANIM_end\" }\n" +
         oil_animation +
         "outputs:\n"
         "  - { from: rpm.rotation, to: gauges/servo.0, calibrate: [[0, 1000], [270, 2000]], park: 0 %SLEW% }\n" +
         oil_output;
}

// Only the rpm needle: the sim device `engine` as `engine` declares it (its rpm channel, its
// faults), engine/rpm -> sim/rpm[0] -> gauges/servo.0 (park 0, then `servo_extra`).
inline std::string rpm_needle_panel(const std::string& engine, const std::string& servo_extra = "") {
  return "panel: t\n"
         "devices:\n"
         "  engine: " + engine + "\n"
         "  gauges: { driver: sim }\n"
         "inputs:\n"
         "  - { from: engine/rpm, to: \"sim/rpm[0]\" }\n"
         "animations:\n"
         "  rpm: { anim: \"ANIM_begin\\nANIM_rotate 0 0 1 0 270 0 3500 sim/rpm[0]\\nANIM_end\" }\n"
         "outputs:\n"
         "  - { from: rpm.rotation, to: gauges/servo.0, calibrate: [[0, 1000], [270, 2000]], park: 0" + servo_extra + " }\n";
}

struct Fixture : ::testing::Test {
  using milliseconds = std::chrono::milliseconds;
  boost::asio::io_context loop;
  std::shared_ptr<sim::OutputRecorder> recorder = std::make_shared<sim::OutputRecorder>();
  std::unique_ptr<PanelRuntime> rt;

  void build(std::string text, std::string slew = "") {
    if (auto pos = text.find("%SLEW%"); pos != std::string::npos) text.replace(pos, 6, slew);
    rt = make(text);
    ASSERT_TRUE(rt);
    rt->start();
    spin(milliseconds(20));
  }
  // A runtime for `text`, built but not started (sim_link: the panel has an X-Plane link).
  std::unique_ptr<PanelRuntime> make(const std::string& text, bool sim_link = false) {
    Diagnostics diags;
    auto panel = config::load_panel_text(text, "t.yaml", diags);
    EXPECT_TRUE(panel) << diags.format();
    if (!panel) return nullptr;
    PanelRuntime::Options o;
    o.recorder = recorder;
    o.sim_link = sim_link;
    auto r = PanelRuntime::build(*panel, loop, o, diags);
    EXPECT_TRUE(r) << diags.format();
    return r;
  }
  // A reload as the daemon does it: the next runtime for `text`, built, given this one's
  // positions, not started (nullptr, the test failed, when it does not build).
  std::unique_ptr<PanelRuntime> handed_over(const std::string& text, bool sim_link = false) {
    auto positions = rt->handover();
    auto next = make(text, sim_link);
    if (next) next->adopt_positions(positions);
    return next;
  }
  // The guarantee over everything recorded so far ("" when it holds).
  std::string guarantee() { return recording::describe(recording::check_recording(recorder->lines())); }
  // run_for() leaves the context stopped once it runs out of work: restart before each spin.
  std::size_t spin(milliseconds d) {
    loop.restart();
    return loop.run_for(d);
  }
  sim::SimDriver& sim(const char* name) { return dynamic_cast<sim::SimDriver&>(*rt->device(name)); }
  std::vector<sim::Record> writes(const std::string& channel) {
    std::vector<sim::Record> out;
    for (auto& r : recorder->records())
      if (r.channel == channel) out.push_back(r);
    return out;
  }
};

}  // namespace pb::daemon
