// The YAML device entry of a gpio device: what is accepted, and the exact messages (with
// FILE:LINE:COL) for what is not.
#include "drivers/gpio/gpio_settings.hpp"

#include <gtest/gtest.h>

#include "support/settings_parse.hpp"

namespace pb::gpio {
namespace {

using namespace std::chrono_literals;

const test::SettingsFamily family{"devices.pi", parse_gpio_settings};

TEST(GpioSettings, FullEntry) {
  const auto s = family.accept(
      "driver: gpio\n"
      "chip: gpiochip0\n"
      "debounce: 5ms\n"
      "reconnect: { first_ms: 100, max_ms: 2000 }\n"
      "inputs:\n"
      "  gear:   { line: 17, bias: pull-up, active_low: true }\n"
      "  enc.a:  { line: GPIO22, bias: pull-up, debounce: 0 }\n"
      "  enc.b:  23\n"
      "matrix:\n"
      "  keys: { rows: [5, 6, 7], columns: [12, 13, 16], scan_hz: 200, active_low: true }\n"
      "outputs:\n"
      "  gear_lamp: { line: 24, active_low: false }\n"
      "  warn: { line: GPIO25, active_low: true, open_drain: true }\n");
  EXPECT_EQ(s.chip, "gpiochip0");
  EXPECT_EQ(s.debounce, 5000us);
  EXPECT_EQ(s.reconnect.first, 100ms);
  EXPECT_EQ(s.reconnect.max, 2000ms);
  EXPECT_EQ(s.consumer, "panelbridge");
  ASSERT_EQ(s.inputs.size(), 3u);
  EXPECT_EQ(s.inputs[0].channel, "gear");
  EXPECT_EQ(s.inputs[0].line, (LineRef{17u, {}}));
  EXPECT_EQ(s.inputs[0].bias, Bias::pull_up);
  EXPECT_TRUE(s.inputs[0].active_low);
  EXPECT_EQ(s.inputs[0].debounce, 5000us);  // the device's default
  EXPECT_EQ(s.inputs[1].line, (LineRef{std::nullopt, "GPIO22"}));
  EXPECT_EQ(s.inputs[1].debounce, 0us);
  EXPECT_EQ(s.inputs[2].line, (LineRef{23u, {}}));  // the short form
  EXPECT_EQ(s.inputs[2].bias, Bias::as_is);
  ASSERT_EQ(s.matrices.size(), 1u);
  const auto& m = s.matrices[0];
  EXPECT_EQ(m.name, "keys");
  EXPECT_EQ(m.rows.size(), 3u);
  EXPECT_EQ(m.columns[2], (LineRef{16u, {}}));
  EXPECT_EQ(m.scan_hz, 200);
  EXPECT_TRUE(m.active_low);
  EXPECT_EQ(m.bias, Bias::pull_up);  // columns pulled up when active low
  EXPECT_EQ(m.debounce, 5000us);
  EXPECT_EQ(m.idle_rows, IdleRows::released);
  ASSERT_EQ(s.outputs.size(), 2u);
  EXPECT_EQ(s.outputs[0].channel, "gear_lamp");
  EXPECT_FALSE(s.outputs[0].active_low);
  EXPECT_TRUE(s.outputs[1].active_low);
  EXPECT_TRUE(s.outputs[1].open_drain);
}

TEST(GpioSettings, ActiveHighMatrixPullsColumnsDown) {
  const auto s = family.accept("chip: 0\nmatrix:\n  k: { rows: [1], columns: [2], active_low: false, idle_rows: driven }\n");
  EXPECT_EQ(s.matrices[0].idle_rows, IdleRows::driven);
  EXPECT_EQ(s.matrices[0].bias, Bias::pull_down);
  EXPECT_EQ(s.matrices[0].scan_hz, 100);
}

// Each entry refused, with all its messages to the letter (or the texts they must hold).
const std::vector<test::Refusal> kRefusals = {
    {.name = "MissingChip",
     .yaml = "driver: gpio\ninputs: { a: 1 }\n",
     .exactly = "panel.yaml:1:1: error: devices.pi: missing required key 'chip'\n"},
    {.name = "UnknownBiasNamesTheValidOnes",
     .yaml = "chip: gpiochip0\ninputs:\n  gear: { line: 17, bias: pullup }\n",
     .exactly = "panel.yaml:3:27: error: devices.pi.inputs.gear.bias: unknown value 'pullup' (did you mean 'pull-up'?); "
                "valid: as-is, disable, pull-up or pull-down\n"},
    {.name = "DurationWithoutUnit",
     .yaml = "chip: gpiochip0\ndebounce: 5\noutputs: { lamp: 3 }\n",
     .exactly = "panel.yaml:2:11: error: devices.pi.debounce: a duration needs a unit (us, ms or s), e.g. 5ms; got '5'\n"},
    {.name = "BadLineAtItsListItem",
     .yaml = "chip: gpiochip0\nmatrix:\n  keys: { rows: [5, -6], columns: [12] }\n",
     .exactly = "panel.yaml:3:21: error: devices.pi.matrix.keys.rows[1]: expected a line offset 0..65535 or a line name, "
                "got '-6'\n"},
    {.name = "LineUsedTwiceNamesTheFirstUse",
     .yaml = "chip: gpiochip0\ninputs:\n  gear: 17\noutputs:\n  lamp: { line: 17 }\n",
     .exactly = "panel.yaml:5:9: error: devices.pi.outputs.lamp: line 17 is already used by devices.pi.inputs.gear; a line "
                "serves one channel\n"},
    {.name = "ChannelDeclaredTwice",
     .yaml = "chip: gpiochip0\ninputs:\n  gear: 17\noutputs:\n  gear: 18\n",
     .exactly = "panel.yaml:5:3: error: devices.pi.outputs.gear: channel 'gear' is already declared by "
                "devices.pi.inputs.gear\n"},
    {.name = "MatrixKeyNameCollidesWithAnInput",
     .yaml = "chip: gpiochip0\ninputs:\n  keys.0.1: 4\nmatrix:\n  keys: { rows: [5], columns: [6, 7] }\n",
     .contains = {"panel.yaml:5:3: error: devices.pi.matrix.keys: channel 'keys.0.1' is already declared by "
                  "devices.pi.inputs.keys.0.1"}},
    {.name = "UnknownKeySuggestsTheClosest",
     .yaml = "chip: gpiochip0\ninputs:\n  gear: { line: 17, active_lo: true }\n",
     .contains = {"panel.yaml:3:", "active_low"}},
    {.name = "ScanRateOutOfRange",
     .yaml = "chip: gpiochip0\nmatrix:\n  keys: { rows: [5], columns: [6], scan_hz: 0 }\n",
     .exactly = "panel.yaml:3:45: error: devices.pi.matrix.keys.scan_hz: 0 is out of range; valid: from 1 to 2000\n"},
    {.name = "MatrixNeedsRowsAndColumns",
     .yaml = "chip: gpiochip0\nmatrix:\n  keys: { rows: [] }\n",
     .exactly = "panel.yaml:3:17: error: devices.pi.matrix.keys.rows: expected a list of lines, e.g. [5, 6, 7]\n"
                "panel.yaml:3:9: error: devices.pi.matrix.keys: missing required key 'columns'\n"},
    {.name = "ADeviceWithoutLines",
     .yaml = "chip: gpiochip0\n",
     .exactly = "panel.yaml:1:7: error: devices.pi: a gpio device declares at least one of inputs:, matrix: or outputs:\n"},
    {.name = "ChannelNameWithASlash",
     .yaml = "chip: gpiochip0\ninputs:\n  a/b: 3\n",
     .exactly = "panel.yaml:3:3: error: devices.pi.inputs.a/b: a channel name is not empty and has no '/' or spaces, got "
                "'a/b'\n"},
};

PB_REFUSED_ENTRIES(Gpio, family, kRefusals);

}  // namespace
}  // namespace pb::gpio
