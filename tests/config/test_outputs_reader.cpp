// The outputs: section: the `from:` forms (a block's rotation, translation, visibility or a
// dataref), the device channel, and the chain's calibrate/limits/slew/deadband/park/on_stale.
#include <gtest/gtest.h>

#include <optional>

#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::Lines;

// kDevices (1-8), two animations (9-11), "outputs:" (12), the given lines from line 13.
constexpr const char* kAnimations =
    "animations:\n"
    "  rpm: { anim: \"ANIM_begin\\nANIM_rotate 0 0 -1 0 270 0 3500 sim/rpm\\nANIM_end\" }\n"
    "  lamp: { anim: \"ANIM_begin\\nANIM_show 1 1 sim/lamp\\nANIM_end\" }\n";

std::string panel(const std::string& lines) {
  return std::string(test::kDevices) + kAnimations + "outputs:\n" + lines;
}
Lines outputs(const std::string& lines) { return test::load_lines(panel(lines)); }

TEST(OutputsReader, UnknownAnimationSuggests) {
  EXPECT_EQ(outputs("  - { from: rmp.rotation, to: gauges/servo.0 }\n"),
            Lines{"p.yaml:13:13: error: outputs[0].from: no animation named 'rmp' (did you mean 'rpm'?); the "
                  "animations are: rpm, lamp"});
}

// As an unknown device lists the devices: a name far from every animation still lists them.
TEST(OutputsReader, UnknownAnimationListsTheAnimations) {
  EXPECT_EQ(outputs("  - { from: airspeed.rotation, to: gauges/servo.0 }\n"),
            Lines{"p.yaml:13:13: error: outputs[0].from: no animation named 'airspeed'; the animations are: rpm, lamp"});
}

// An animation whose .obj failed is still declared: an output naming another one is told the
// declared names, not that the section defines none.
TEST(OutputsReader, UnknownAnimationBesideAFailedOneListsIt) {
  const auto lines = test::load_lines(std::string(test::kDevices) +
                                      "animations:\n  asi: { obj: missing.obj }\n"
                                      "outputs:\n  - { from: airspeed.rotation, to: gauges/servo.0 }\n");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "p.yaml:12:13: error: outputs[0].from: no animation named 'airspeed'; the animations are: asi");
}

TEST(OutputsReader, NoAnimationsSection) {
  EXPECT_EQ(test::load_lines(std::string(test::kDevices) + "outputs:\n  - { from: rpm.rotation, to: gauges/servo.0 }\n"),
            Lines{"p.yaml:10:13: error: outputs[0].from: no animation named 'rpm'; the animations: section defines "
                  "none"});
}

TEST(OutputsReader, OutputOfAFailedAnimationIsNotReportedAgain) {
  EXPECT_EQ(test::load_lines(std::string(test::kDevices) +
                             "animations:\n  bad: { obj: missing.obj }\n"
                             "outputs:\n  - { from: bad.rotation, to: gauges/servo.0 }\n"),
            Lines{"p.yaml:10:15: error: animations.bad.obj: missing.obj: cannot open the .obj file: No such file or "
                  "directory (paths are relative to the panel file)"});
}

TEST(OutputsReader, RotationOfABlockWithoutRotation) {
  EXPECT_EQ(outputs("  - { from: lamp.rotation, to: gauges/lamp.0 }\n"),
            Lines{"p.yaml:13:13: error: outputs[0].from: block at line 1 of animation lamp has no moving rotation "
                  "(every rotation on its chain is constant: part of the frame, not of a needle); use .translation, "
                  ".visible, or name a constant axis with 'lamp.rotation about [x, y, z]'"});
}

// A file written in XPlane2Blender's style (tests/config/fixtures/obj/xp2b_gauges.obj): a
// constant key table (the face's 74.3 degree tilt about X) before the needle's moving one.
const std::string kObjDir = std::string(PB_SOURCE_DIR) + "/tests/config/fixtures/obj";
Lines exporter_outputs(const std::string& anims, const std::string& lines, std::optional<PanelConfig>* cfg = nullptr) {
  Diagnostics d;
  auto c = load_panel_text(std::string(test::kDevices) + "animations:\n" + anims + "outputs:\n" + lines,
                           kObjDir + "/p.yaml", d);
  if (cfg) *cfg = std::move(c);
  return test::lines_of(d);
}

TEST(OutputsReader, RotationIsTheMovingAxisOfAnExportersBlock) {
  std::optional<PanelConfig> cfg;
  EXPECT_EQ(exporter_outputs("  asi: { obj: xp2b_gauges.obj, block: { line: 25 } }\n",
                             "  - { from: asi.rotation, to: gauges/servo.0 }\n", &cfg),
            Lines{});
  ASSERT_TRUE(cfg);
  const auto& anim = *cfg->animation("asi");
  obj8::Evaluator ev(*anim.model);
  const auto axis = ev.default_axis(anim.block);
  ASSERT_TRUE(axis);  // about Y, the needle; not the tilt about X
  EXPECT_DOUBLE_EQ(axis->y, 1.0);
  EXPECT_DOUBLE_EQ(axis->x, 0.0);
}

TEST(OutputsReader, TwoMovingAxesListEachWithItsRangeAndWhatToWrite) {
  EXPECT_EQ(exporter_outputs("  adi: { obj: xp2b_gauges.obj, block: { line: 41 } }\n",
                             "  - { from: adi.rotation, to: gauges/servo.0 }\n"),
            Lines{kObjDir + "/p.yaml:12:13: error: outputs[0].from: block at line 41 of animation adi moves about 2 "
                            "axes; write 'adi.rotation about [x, y, z]' with the one this output follows:\n"
                            "  rotation about [0, 0, 1]: -90 to 90 degrees (line 42)\n"
                            "  rotation about [1, 0, 0]: -30 to 30 degrees (line 46)"});
  EXPECT_EQ(exporter_outputs("  adi: { obj: xp2b_gauges.obj, block: { line: 41 } }\n",
                             "  - { from: 'adi.rotation about [1, 0, 0]', to: gauges/servo.0 }\n"),
            Lines{});
}

// The face's tilt named as the axis passes (a constant can be wanted) but is said never to move,
// with the axis that does.
TEST(OutputsReader, ARotationAboutAConstantAxisIsSaidNeverToMove) {
  EXPECT_EQ(exporter_outputs("  asi: { obj: xp2b_gauges.obj, block: { line: 25 } }\n",
                             "  - { from: 'asi.rotation about [1, 0, 0]', to: gauges/servo.0 }\n"),
            Lines{kObjDir + "/p.yaml:12:13: warning: outputs[0].from: asi.rotation about [1, 0, 0] never moves: "
                            "nothing on the chain of the block at line 25 rotates about [1, 0, 0] with the datarefs "
                            "(a constant key table there is part of the frame, such as a gauge face's tilt); what "
                            "moves:\n  asi.rotation about [0, 1, 0]: -300 to 0 degrees (line 32)"});
  // The needle's own axis, either way round, moves.
  EXPECT_EQ(exporter_outputs("  asi: { obj: xp2b_gauges.obj, block: { line: 25 } }\n",
                             "  - { from: 'asi.rotation about [0, -1, 0]', to: gauges/servo.0 }\n"),
            Lines{});
}

TEST(OutputsReader, AConstantRotationOnlyIsNoNeedle) {
  EXPECT_EQ(exporter_outputs("  clock: { obj: xp2b_gauges.obj, block: { line: 54 } }\n",
                             "  - { from: clock.rotation, to: gauges/servo.0 }\n"),
            Lines{kObjDir + "/p.yaml:12:13: error: outputs[0].from: block at line 54 of animation clock has no "
                            "moving rotation (every rotation on its chain is constant: part of the frame, not of a "
                            "needle); use .translation, .visible, or name a constant axis with 'clock.rotation about "
                            "[x, y, z]'"});
}

TEST(OutputsReader, BareTranslationIsTheMovingDirection) {
  EXPECT_EQ(outputs("  - { from: lever.translation, to: gauges/servo.0 }\n").size(), 1u);  // no such animation
  const std::string anims =
      "animations:\n"
      "  lever: { anim: \"ANIM_begin\\nANIM_trans 0 0 0 0 0 0\\nANIM_trans 0 0.01 0 0 0.05 0 0 1 sim/lever\\nANIM_end\" }\n"
      "  bent: { anim: \"ANIM_begin\\nANIM_trans_begin sim/b\\nANIM_trans_key 0 0 0 0\\nANIM_trans_key 1 1 0 0\\n"
      "ANIM_trans_key 2 1 1 0\\nANIM_trans_end\\nANIM_end\" }\n";
  EXPECT_EQ(test::load_lines(std::string(test::kDevices) + anims + "outputs:\n  - { from: lever.translation, to: gauges/servo.0 }\n"),
            Lines{});
  EXPECT_EQ(test::load_lines(std::string(test::kDevices) + anims + "outputs:\n  - { from: bent.translation, to: gauges/servo.0 }\n"),
            Lines{"p.yaml:13:13: error: outputs[0].from: block at line 1 of animation bent moves along no single "
                  "line (its keys bend); write 'bent.translation about [x, y, z]' (or .translation.x|y|z) for the "
                  "component to drive:\n  translation about [0.7071, 0.7071, 0]: 0 to 1.4142 metres (line 2)"});
}

TEST(OutputsReader, UnknownFromForm) {
  EXPECT_EQ(outputs("  - { from: rpm.angle, to: gauges/servo.0 }\n"),
            Lines{"p.yaml:13:13: error: outputs[0].from: unknown value 'angle' of animation rpm; expected "
                  "NAME.rotation, NAME.rotation about [x, y, z], NAME.translation, NAME.translation.x|y|z, "
                  "NAME.translation about [x, y, z], NAME.visible, or a dataref such as sim/cockpit2/switches/landing_lights_on"});
}

TEST(OutputsReader, BadAxis) {
  EXPECT_EQ(outputs("  - { from: 'rpm.rotation about [0, 0]', to: gauges/servo.0 }\n"),
            Lines{"p.yaml:13:13: error: outputs[0].from: the axis is written [x, y, z] with three numbers, not all "
                  "zero; got 'rotation about [0, 0]'"});
}

TEST(OutputsReader, BadDatarefSource) {
  EXPECT_EQ(outputs("  - { from: 'sim/x y', to: gauges/servo.0 }\n"),
            Lines{"p.yaml:13:13: error: outputs[0].from: 'sim/x y' is not a dataref name: a dataref name has no spaces "
                  "or control characters"});
}

TEST(OutputsReader, BadLimits) {
  EXPECT_EQ(outputs("  - { from: rpm.rotation, to: gauges/servo.0, limits: [2100, 900] }\n"
                    "  - { from: rpm.rotation, to: gauges/servo.1, limits: [1000] }\n"
                    "  - { from: lamp.visible, to: gauges/lamp.0, limits: [low, 1] }\n"),
            (Lines{"p.yaml:13:55: error: outputs[0].limits: expected [low, high] in device units with low < high",
                   "p.yaml:14:55: error: outputs[1].limits: expected [low, high] in device units with low < high",
                   "p.yaml:15:55: error: outputs[2].limits: expected a number, got 'low'"}));
}

TEST(OutputsReader, CalibrateNotIncreasing) {
  EXPECT_EQ(outputs("  - { from: rpm.rotation, to: gauges/servo.0, calibrate: [[270, 2000], [0, 1000]] }\n"),
            Lines{"p.yaml:13:58: error: outputs[0].calibrate: the from values (first numbers) must increase from "
                  "point to point (point 2, [0, 1000], is not above point 1, [270, 2000]); the same table turned "
                  "round is [[0, 1000], [270, 2000]]; to turn the other way, keep them increasing and let the device "
                  "values fall: [[0, 2000], [270, 1000]]"});
}

TEST(OutputsReader, UnknownKeySuggests) {
  EXPECT_EQ(outputs("  - from: rpm.rotation\n    to: gauges/servo.0\n    slw: 360\n"),
            Lines{"p.yaml:15:5: error: outputs[0]: unknown key 'slw' (did you mean 'slew'?); valid keys: calibrate, "
                  "deadband, from, hysteresis, limits, lit_when, off_delay, off_when_parked, on_stale, park, "
                  "slew, threshold or to"});
}

TEST(OutputsReader, OnStaleChoice) {
  EXPECT_EQ(outputs("  - { from: rpm.rotation, to: gauges/servo.0, on_stale: keep }\n"),
            Lines{"p.yaml:13:57: error: outputs[0].on_stale: unknown value 'keep'; valid: park or hold"});
}

TEST(OutputsReader, ThresholdLampAndOffWhenParked) {
  Diagnostics d;
  const auto cfg = test::loaded(panel("  - { from: 'sim/volts', to: gauges/lamp.0, threshold: 24, lit_when: below, hysteresis: 0.5 }\n"
      "  - { from: rpm.rotation, to: gauges/servo.0, off_when_parked: true }\n"), d);
  ASSERT_EQ(cfg.outputs.size(), 2u);
  ASSERT_TRUE(cfg.outputs[0].threshold);
  EXPECT_EQ(*cfg.outputs[0].threshold, 24.0);
  EXPECT_TRUE(cfg.outputs[0].lit_below);
  EXPECT_EQ(cfg.outputs[0].hysteresis, 0.5);
  EXPECT_FALSE(cfg.outputs[0].off_when_parked);
  EXPECT_TRUE(cfg.outputs[1].off_when_parked);
  EXPECT_FALSE(cfg.outputs[1].threshold);
}

TEST(OutputsReader, OffDelayNeedsOffWhenParked) {
  EXPECT_EQ(outputs("  - { from: rpm.rotation, to: gauges/servo.0, off_delay: 1 }\n"),
            Lines{"p.yaml:13:58: error: outputs[0].off_delay: off_delay needs off_when_parked: true (it is how long a "
                  "parked output is still driven)"});
  EXPECT_EQ(outputs("  - { from: rpm.rotation, to: gauges/servo.0, off_when_parked: true, off_delay: 11 }\n"),
            Lines{"p.yaml:13:81: error: outputs[0].off_delay: 11 is out of range; valid: from 0 to 10"});
}

TEST(OutputsReader, LitWhenWithoutThresholdAndBadChoice) {
  EXPECT_EQ(outputs("  - { from: 'sim/volts', to: gauges/lamp.0, lit_when: below }\n"),
            Lines{"p.yaml:13:55: error: outputs[0].lit_when: lit_when needs a threshold: (the level that lights "
                  "the lamp)"});
  EXPECT_EQ(outputs("  - { from: 'sim/volts', to: gauges/lamp.0, threshold: 1, lit_when: under }\n"),
            Lines{"p.yaml:13:69: error: outputs[0].lit_when: unknown value 'under'; valid: above or below"});
}

TEST(OutputsReader, NegativeSlewOutOfRange) {
  EXPECT_EQ(outputs("  - { from: rpm.rotation, to: gauges/servo.0, slew: -1 }\n"),
            Lines{"p.yaml:13:53: error: outputs[0].slew: -1 is out of range; valid: 0 or more"});
}

TEST(OutputsReader, UnknownDeviceInToSuggests) {
  EXPECT_EQ(outputs("  - { from: rpm.rotation, to: gauge/servo.0 }\n"),
            Lines{"p.yaml:13:31: error: outputs[0].to: no device named 'gauge' (did you mean 'gauges'?); devices: "
                  "quadrant, gauges"});
}

TEST(OutputsReader, FromFormsTypedValues) {
  Diagnostics d;
  const auto cfg = test::loaded(panel("  - { from: rpm.rotation, to: gauges/servo.0, on_stale: hold }\n"
      "  - { from: 'rpm.rotation about [1, 0, 0]', to: gauges/servo.1 }\n"
      "  - { from: rpm.translation.y, to: gauges/t.y }\n"
      "  - { from: lamp.visible, to: gauges/lamp.0 }\n"
      "  - { from: 'sim/x[2]', to: gauges/lamp.1 }\n"), d);
  ASSERT_EQ(cfg.outputs.size(), 5u);
  const auto& o = cfg.outputs;
  EXPECT_EQ(o[0].source, OutputSource::rotation);
  EXPECT_FALSE(o[0].axis);  // the block's own axis, found when the runtime is built
  EXPECT_TRUE(o[0].hold_when_stale);
  EXPECT_EQ(o[1].source, OutputSource::rotation);
  ASSERT_TRUE(o[1].axis);
  EXPECT_EQ(o[1].axis->x, 1.0);
  EXPECT_EQ(o[2].source, OutputSource::translation);
  ASSERT_TRUE(o[2].axis);
  EXPECT_EQ(o[2].axis->y, 1.0);
  EXPECT_EQ(o[3].source, OutputSource::visible);
  EXPECT_FALSE(o[3].hold_when_stale);
  EXPECT_EQ(o[4].source, OutputSource::dataref);
  EXPECT_EQ(o[4].dataref, "sim/x[2]");
}

}  // namespace
}  // namespace pb::config
