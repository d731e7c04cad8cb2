// Runs INSIDE the test VM: a whole panel (PanelRuntime, in process) on a gpio-sim chip. The
// test pulls lines the way switches and an encoder do and reads the datarefs on the bus; the
// lamps the panel drives (a block's visibility, a dataref threshold) are read back from the sim.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <functional>

#include "daemon/runtime/panel_runtime.hpp"
#include "drivers/sim/sim_driver.hpp"
#include "gpio_sim_chip.hpp"
#include "support/run_loop.hpp"

namespace pb::daemon {
namespace {

using namespace std::chrono_literals;

constexpr unsigned kGear = 0, kEncA = 1, kEncB = 2, kGearLamp = 5, kVoltsLamp = 6;

const char* kPanel = R"(panel: gpio-panel
devices:
  pi:
    driver: gpio
    chip: pb-vm-panel
    debounce: 2ms
    inputs:
      gear:  { line: 0, active_low: true }
      hdg.a: { line: 1, debounce: 0 }
      hdg.b: { line: 2, debounce: 0 }
    outputs:
      gear_lamp: 5
      volts_lamp: 6
  engine: { driver: sim, channels: { volts: { generate: none } } }
inputs:
  - { from: pi/gear, to: sim/gear_handle, mode: momentary }
  - encoder: { a: pi/hdg.a, b: pi/hdg.b, transitions: 4, step: 1, min: 0, max: 360, wrap: true }
    to: sim/heading
  - { from: engine/volts, to: sim/volts }
animations:
  gear: { anim: "ANIM_begin\nANIM_hide 0 0.5 sim/gear_handle\nANIM_end" }
outputs:
  - { from: gear.visible, to: pi/gear_lamp }
  - { from: sim/volts, to: pi/volts_lamp, threshold: 24, lit_when: below }
)";

class GpioPanel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { test::require_gpio_sim(); }
  void SetUp() override {
    chip_ = std::make_unique<test::GpioSimChip>("pbpanel", "pb-vm-panel", 8);
    chip_->pull(kGear, true);  // the gear switch is open (active low): handle up
    chip_->pull(kEncA, false);
    chip_->pull(kEncB, false);
    Diagnostics diags;
    panel_ = config::load_panel_text(kPanel, "gpio-panel.yaml", diags);
    ASSERT_TRUE(panel_) << diags.format();
    rt_ = PanelRuntime::build(*panel_, loop_, {}, diags);
    ASSERT_TRUE(rt_) << diags.format();
    rt_->start();
    ASSERT_TRUE(until([&] { return rt_->status().devices_online == 2u; })) << rt_->status().line();
  }
  void TearDown() override {
    if (rt_) rt_->stop();
  }
  void spin(std::chrono::milliseconds d) {
    loop_.restart();
    loop_.run_for(d);
  }
  bool until(const std::function<bool()>& done) { return test::run_loop_until(loop_, done, 5s, 10ms); }
  double value(const char* dataref) const { return rt_->bus().get(*rt_->names().find(dataref)); }
  // One detent of the encoder: the Gray sequence b-leads (up) or a-leads (down).
  void detent(bool up) {
    const unsigned first = up ? kEncB : kEncA, second = up ? kEncA : kEncB;
    for (auto [line, level] : {std::pair{first, true}, {second, true}, {first, false}, {second, false}}) {
      chip_->pull(line, level);
      spin(3ms);
    }
  }

  std::unique_ptr<test::GpioSimChip> chip_;
  boost::asio::io_context loop_;
  std::optional<config::PanelConfig> panel_;  // the runtime keeps its own copy
  std::unique_ptr<PanelRuntime> rt_;
};

TEST_F(GpioPanel, TheGearSwitchMovesItsDatarefAndTheLampFollowsTheBlock) {
  ASSERT_EQ(rt_->status().devices_online, 2u) << rt_->status().line();
  EXPECT_EQ(value("sim/gear_handle"), 0.0);  // read at start: the panel matches the switch
  EXPECT_EQ(chip_->value(kGearLamp), 0);
  chip_->pull(kGear, false);  // closed to ground: handle down
  ASSERT_TRUE(until([&] { return value("sim/gear_handle") == 1.0; }));
  ASSERT_TRUE(until([&] { return chip_->value(kGearLamp) == 1; }));
  chip_->pull(kGear, true);
  ASSERT_TRUE(until([&] { return chip_->value(kGearLamp) == 0; }));
  EXPECT_EQ(value("sim/gear_handle"), 0.0);
}

TEST_F(GpioPanel, EncoderDetentsStepTheHeadingBothWaysAndWrap) {
  for (int i = 0; i < 3; ++i) detent(true);
  ASSERT_TRUE(until([&] { return value("sim/heading") == 3.0; })) << value("sim/heading");
  detent(false);
  ASSERT_TRUE(until([&] { return value("sim/heading") == 2.0; })) << value("sim/heading");
  for (int i = 0; i < 3; ++i) detent(false);
  ASSERT_TRUE(until([&] { return value("sim/heading") == 359.0; })) << value("sim/heading");
  // Contact bounce on one line (a goes up and down again) is not a detent.
  chip_->pull(kEncA, true);
  spin(3ms);
  chip_->pull(kEncA, false);
  spin(50ms);  // the test's subject: nothing follows the bounce in that time
  EXPECT_EQ(value("sim/heading"), 359.0);
}

TEST_F(GpioPanel, ALowVoltsLampLightsBelowItsThresholdAndStopsDark) {
  auto& engine = dynamic_cast<sim::SimDriver&>(*rt_->device("engine"));
  engine.inject("volts", 28.0);
  ASSERT_TRUE(until([&] { return value("sim/volts") == 28.0; }));
  spin(20ms);  // the test's subject: the lamp stays dark at 28 V
  EXPECT_EQ(chip_->value(kVoltsLamp), 0);
  engine.inject("volts", 23.5);
  ASSERT_TRUE(until([&] { return chip_->value(kVoltsLamp) == 1; }));
  rt_->stop();  // parks: a lamp rests dark
  rt_.reset();
  EXPECT_EQ(chip_->value(kVoltsLamp), 0);
}

}  // namespace
}  // namespace pb::daemon
