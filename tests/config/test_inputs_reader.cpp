// The inputs: section: the kind follows from the keys; each kind's keys are checked, with the
// exact message and position of each mistake.
#include <gtest/gtest.h>

#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::Lines;

// kDevices (lines 1-8), "inputs:" (line 9), then the given lines from line 10.
Lines inputs(const std::string& lines) { return test::load_lines(std::string(test::kDevices) + "inputs:\n" + lines); }

constexpr const char* kAxis = "  - from: quadrant/axis.Z\n    to: sim/a\n";  // lines 10-11

TEST(InputsReader, UnknownKeySuggestsAndListsTheAxisKeys) {
  EXPECT_EQ(inputs(std::string(kAxis) + "    calibrat: [[0, 0], [1, 1]]\n"),
            Lines{"p.yaml:12:5: error: inputs[0]: unknown key 'calibrat' (did you mean 'calibrate'?); valid keys: "
                  "calibrate, centre, curve, deadzone, deadzone_ends, from, invert, min_change, mode, smooth or to"});
}

TEST(InputsReader, MisspeltCurveIsSuggested) {
  EXPECT_EQ(inputs(std::string(kAxis) + "    curv: 2\n").at(0),
            "p.yaml:12:5: error: inputs[0]: unknown key 'curv' (did you mean 'curve'?); valid keys: calibrate, centre, "
            "curve, deadzone, deadzone_ends, from, invert, min_change, mode, smooth or to");
}

TEST(InputsReader, NumberExpectedGotText) {
  EXPECT_EQ(inputs(std::string(kAxis) + "    deadzone: wide\n"),
            Lines{"p.yaml:12:15: error: inputs[0].deadzone: expected a number, got 'wide'"});
}

TEST(InputsReader, OutOfRange) {
  EXPECT_EQ(inputs(std::string(kAxis) + "    smooth: 100\n    curve: 50\n"),
            (Lines{"p.yaml:13:12: error: inputs[0].curve: 50 is out of range; valid: from 0.05 to 20",
                   "p.yaml:12:13: error: inputs[0].smooth: 100 is out of range; valid: from 0 to 60"}));
}

TEST(InputsReader, CalibrateTooFewPoints) {
  EXPECT_EQ(inputs(std::string(kAxis) + "    calibrate: [[0, 0]]\n"),
            Lines{"p.yaml:12:16: error: inputs[0].calibrate: needs at least 2 points, got 1"});
}

TEST(InputsReader, CalibrateNotIncreasing) {
  EXPECT_EQ(inputs(std::string(kAxis) + "    calibrate: [[0, 0], [512, 0.5], [512, 1]]\n"),
            Lines{"p.yaml:12:16: error: inputs[0].calibrate: raw values must increase from point to point (point 3, "
                  "[512, 1], is not above point 2, [512, 0.5]); to reverse the direction, keep raw increasing and set "
                  "invert: true"});
}

// A lever calibrated from its far end (raw falling all the way): the same table turned round.
TEST(InputsReader, CalibrateWrittenFromTheFarEndIsTurnedRound) {
  EXPECT_EQ(inputs(std::string(kAxis) + "    calibrate: [[1023, 0], [0, 1]]\n"),
            Lines{"p.yaml:12:16: error: inputs[0].calibrate: raw values must increase from point to point (point 2, "
                  "[0, 1], is not above point 1, [1023, 0]); the same table turned round is [[0, 1], [1023, 0]]; to "
                  "reverse the direction, keep raw increasing and set invert: true"});
}

TEST(InputsReader, FromWithoutChannel) {
  EXPECT_EQ(inputs("  - from: quadrant\n    to: sim/a\n"),
            Lines{"p.yaml:10:11: error: inputs[0].from: expected DEVICE/CHANNEL (e.g. quadrant/axis.Z), got 'quadrant'"});
}

TEST(InputsReader, MissingTo) {
  EXPECT_EQ(inputs("  - from: quadrant/axis.Z\n"), Lines{"p.yaml:10:5: error: inputs[0]: missing required key 'to'"});
}

TEST(InputsReader, BadDatarefNames) {
  EXPECT_EQ(inputs("  - from: quadrant/axis.Z\n    to: a b\n"
                   "  - from: quadrant/axis.Z\n    to: x[1\n"
                   "  - from: quadrant/axis.Z\n    to: x[-1]\n"),
            (Lines{"p.yaml:11:9: error: inputs[0].to: 'a b' is not a dataref name: a dataref name has no spaces or "
                   "control characters",
                   "p.yaml:13:9: error: inputs[1].to: 'x[1' is not a dataref name: an array element is written "
                   "name[i], with ']' last",
                   "p.yaml:15:9: error: inputs[2].to: 'x[-1]' is not a dataref name: an array index is a whole "
                   "number 0 or more, as in name[3]"}));
}

TEST(InputsReader, EncoderWithAButNoB) {
  EXPECT_EQ(inputs("  - encoder: { a: quadrant/button.3 }\n    to: sim/e\n"),
            Lines{"p.yaml:10:14: error: inputs[0].encoder: an encoder has two quadrature lines (a: and b:) or two "
                  "buttons (up: and down:)"});
}

TEST(InputsReader, EncoderLinesAndButtonsTogether) {
  EXPECT_EQ(inputs("  - encoder: { a: quadrant/button.3, b: quadrant/axis.Z, up: quadrant/button.3 }\n    to: sim/e\n"),
            Lines{"p.yaml:10:14: error: inputs[0].encoder: an encoder has two quadrature lines (a: and b:) or two "
                  "buttons (up: and down:)"});
}

TEST(InputsReader, EncoderSettings) {
  EXPECT_EQ(inputs("  - encoder: { a: quadrant/button.3, b: quadrant/axis.Z, transitions: 3, stp: 5 }\n    to: sim/e\n"
                   "  - encoder: { up: quadrant/button.3, down: quadrant/axis.Z, min: 5, max: 5 }\n    to: sim/f\n"
                   "  - encoder: { up: quadrant/button.3, down: quadrant/axis.Z, wrap: true }\n    to: sim/g\n"),
            (Lines{"p.yaml:10:71: error: inputs[0].encoder.transitions: quadrature transitions per detent are 1, 2 "
                   "or 4, got 3",
                   "p.yaml:10:74: error: inputs[0].encoder: unknown key 'stp' (did you mean 'step'?); valid keys: a, "
                   "accel, b, down, max, min, step, transitions, up or wrap",
                   "p.yaml:12:75: error: inputs[1].encoder.max: max must be above min",
                   "p.yaml:14:68: error: inputs[2].encoder.wrap: wrap needs both min and max"}));
}

TEST(InputsReader, EncoderTypedValues) {
  Diagnostics d;
  const auto cfg = test::loaded(std::string(test::kDevices) +
      "inputs:\n  - encoder: { up: quadrant/button.3, down: quadrant/axis.Z, transitions: 2,"
      " step: 0.5, min: -10, max: 10, wrap: yes }\n    to: sim/e\n", d);
  const auto& e = cfg.inputs.at(0).encoder;
  EXPECT_FALSE(e.a);
  EXPECT_EQ(e.up->text(), "quadrant/button.3");
  EXPECT_EQ(e.down->text(), "quadrant/axis.Z");
  EXPECT_EQ(e.transitions, 2);
  EXPECT_DOUBLE_EQ(e.step, 0.5);
  EXPECT_EQ(e.min, -10.0);
  EXPECT_EQ(e.max, 10.0);
  EXPECT_TRUE(e.wrap);
}

TEST(InputsReader, MultiPositionValuesCountMismatch) {
  EXPECT_EQ(inputs("  - positions: [quadrant/axis.Z, quadrant/button.3]\n    values: [0, 1, 2]\n    to: sim/m\n"),
            Lines{"p.yaml:11:13: error: inputs[0].values: give one value per position (2)"});
}

TEST(InputsReader, MultiPositionNeedsTwoPositions) {
  EXPECT_EQ(inputs("  - positions: [quadrant/axis.Z]\n    to: sim/m\n"),
            Lines{"p.yaml:10:16: error: inputs[0].positions: a multi-position switch lists two or more channels, e.g. "
                  "[panel/button.1, panel/button.2]"});
}

TEST(InputsReader, MultiPositionDefaultValuesAreTheIndices) {
  Diagnostics d;
  const auto cfg = test::loaded(std::string(test::kDevices) +
      "inputs:\n  - positions: [quadrant/axis.Z, quadrant/button.3, gauges/x]\n"
      "    none: -1\n    to: sim/m\n", d);
  const auto& in = cfg.inputs.at(0);
  EXPECT_EQ(in.kind, InputKind::multi);
  EXPECT_EQ(in.from.size(), 3u);
  EXPECT_EQ(in.values, (std::vector<double>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(in.none_value, -1);
}

TEST(InputsReader, UnknownModeListsTheValidOnesAndIsOneError) {
  // `on:` belongs to the mode the user meant; it is not reported as unknown too.
  EXPECT_EQ(inputs("  - from: quadrant/button.3\n    to: sim/s\n    mode: togle\n    on: 1\n"),
            Lines{"p.yaml:12:11: error: inputs[0].mode: unknown value 'togle' (did you mean 'toggle'?); valid: axis, "
                  "momentary, toggle or hysteresis"});
}

TEST(InputsReader, SwitchModeRejectsAxisKeys) {
  EXPECT_EQ(inputs("  - from: quadrant/button.3\n    to: sim/s\n    mode: toggle\n    calibrate: [[0, 0], [1, 1]]\n"),
            Lines{"p.yaml:13:5: error: inputs[0]: unknown key 'calibrate'; valid keys: from, mode, off, on or to"});
}

TEST(InputsReader, Hysteresis) {
  EXPECT_EQ(inputs("  - { from: quadrant/axis.Z, to: sim/h, mode: hysteresis }\n"
                   "  - { from: quadrant/axis.Z, to: sim/i, mode: hysteresis, hysteresis: [0.6, 0.4] }\n"
                   "  - { from: quadrant/axis.Z, to: sim/j, mode: hysteresis, hysteresis: 0.5 }\n"),
            (Lines{"p.yaml:10:5: error: inputs[0]: missing required key 'hysteresis'",
                   "p.yaml:11:71: error: inputs[1].hysteresis: [off_below, on_above] with off_below < on_above",
                   "p.yaml:12:71: error: inputs[2].hysteresis: expected [off_below, on_above]"}));
}

TEST(InputsReader, CommandHasNoSpaces) {
  EXPECT_EQ(inputs("  - from: quadrant/button.3\n    command: sim/flaps down\n"),
            Lines{"p.yaml:11:14: error: inputs[0].command: an X-Plane command path has no spaces, e.g. "
                  "sim/flight_controls/flaps_down"});
}

TEST(InputsReader, InputsNotAList) {
  EXPECT_EQ(test::load_lines(std::string(test::kDevices) + "inputs: { from: x }\n"),
            Lines{"p.yaml:9:9: error: inputs: expected a list of inputs (each starting with '- from:' or '- encoder:')"});
}

// Every kind of input, read from the switch-panel example.
TEST(InputsReader, EveryKindTypedValues) {
  Diagnostics d;
  auto cfg = load_panel(std::string(PB_SOURCE_DIR) + "/config/examples/switch-panel.yaml", d);
  ASSERT_TRUE(cfg) << d.format();
  ASSERT_EQ(cfg->inputs.size(), 7u);
  std::vector<InputKind> kinds;
  for (const auto& in : cfg->inputs) kinds.push_back(in.kind);
  EXPECT_EQ(kinds, (std::vector<InputKind>{InputKind::encoder, InputKind::encoder, InputKind::multi, InputKind::toggle,
                                           InputKind::momentary, InputKind::hysteresis, InputKind::command}));
  EXPECT_EQ(cfg->inputs[0].encoder.transitions, 4);
  EXPECT_TRUE(cfg->inputs[0].encoder.wrap);
  EXPECT_EQ(cfg->inputs[2].values, (std::vector<double>{0, 1, 2, 3, 4}));
  EXPECT_EQ(cfg->inputs[2].from.size(), 5u);
  EXPECT_DOUBLE_EQ(cfg->inputs[5].hysteresis_lo, 0.4);
  EXPECT_DOUBLE_EQ(cfg->inputs[5].hysteresis_hi, 0.6);
  EXPECT_EQ(cfg->inputs[6].command, "sim/autopilot/take_off_go_around");
  EXPECT_TRUE(cfg->inputs[6].to.empty());
}

}  // namespace
}  // namespace pb::config
