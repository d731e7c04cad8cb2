// load_panel: the frame of the panel file (YAML syntax, panel, devices, sim, unknown keys) and
// the checks across sections (one writer per dataref, one output per channel, every error of a
// file in one run).
#include <gtest/gtest.h>

#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::kDevices;
using test::Lines;
using test::load_lines;

TEST(PanelLoader, YamlSyntaxErrorAtItsPosition) {
  bool ok = true;
  // yaml-cpp stops at 2:10 ("illegal map value") and 3:1 ("end of sequence flow not found"); the
  // message names the slip itself (test_yaml_syntax.cpp has every kind).
  EXPECT_EQ(load_lines("panel: x\n  devices: y\n", &ok),
            Lines{"p.yaml:2:3: error: YAML syntax: inconsistent indentation: 2 spaces here; indent it 0 spaces, like "
                  "'panel:' on line 1 (line 1 has its value already, so nothing can stand under it)"});
  EXPECT_FALSE(ok);
  EXPECT_EQ(load_lines("panel: x\ndevices: [\n"),
            Lines{"p.yaml:2:10: error: YAML syntax: this '[' is never closed; add the matching ']'"});
}

TEST(PanelLoader, NotAMapping) {
  // Every top-level key is listed, and the file is said to be what it is.
  const std::string keys = "a panel file is a mapping with the keys panel, stop_within, devices, sim, inputs, "
                           "animations, aircraft, outputs, share, web; start with panel: NAME and devices: at the left margin, see "
                           "config/examples/demo.yaml";
  EXPECT_EQ(load_lines("- a\n"),
            Lines{"p.yaml:1:1: error: this file is a list (it starts with '-' or '['), not a mapping; " + keys});
  EXPECT_EQ(load_lines("[{\"panel\": \"x\", \"devices\": {}}]\n"),
            Lines{"p.yaml:1:1: error: this file is a list (it starts with '-' or '['), not a mapping; " + keys});
  EXPECT_EQ(load_lines("just words\n"),
            Lines{"p.yaml:1:1: error: this file is a single value ('just words'), not a mapping; " + keys});
  const Lines nothing{"p.yaml: error: the panel file has no YAML in it (only comments or blank lines); a panel file "
                      "has at least panel: NAME and devices:, see config/examples/demo.yaml"};
  EXPECT_EQ(load_lines(""), nothing);
  EXPECT_EQ(load_lines("# a panel, one day\n\n"), nothing);
}

TEST(PanelLoader, MissingPanel) {
  EXPECT_EQ(load_lines("devices:\n  q: { driver: sim }\n"),
            Lines{"p.yaml:1:1: error: panel file: missing required key 'panel'"});
}

TEST(PanelLoader, MissingDevices) {
  EXPECT_EQ(load_lines("panel: t\n"), Lines{"p.yaml:1:1: error: panel file: missing required key 'devices'"});
}

TEST(PanelLoader, InvalidPanelName) {
  EXPECT_EQ(load_lines("panel: my panel\ndevices: { q: { driver: sim } }\n"),
            Lines{"p.yaml:1:8: error: panel: 'my panel' is not a valid panel name: use letters, digits, '-' and '_' "
                  "(it names the systemd instance)"});
}

TEST(PanelLoader, UnknownTopLevelKeySuggests) {
  EXPECT_EQ(load_lines(std::string(kDevices) + "outptus: []\n"),
            Lines{"p.yaml:9:1: error: panel file: unknown key 'outptus' (did you mean 'outputs'?); valid keys: "
                  "aircraft, animations, devices, inputs, outputs, panel, share, sim, stop_within or web"});
}

TEST(PanelLoader, DuplicateTopLevelKey) {
  EXPECT_EQ(load_lines(std::string(kDevices) + "inputs: []\ninputs: []\n"),
            Lines{"p.yaml:10:1: error: panel file: duplicate key 'inputs' (first at line 9); a key appears once in a "
                  "mapping"});
}

TEST(PanelLoader, DevicesNotAMapping) {
  EXPECT_EQ(load_lines("panel: t\ndevices: [a]\n"),
            Lines{"p.yaml:2:10: error: devices: expected a mapping of device name: { driver: ..., ... }"});
}

TEST(PanelLoader, DeviceWithoutDriverIsOneError) {
  // The input naming the device is not reported as naming an unknown device too.
  EXPECT_EQ(load_lines("panel: t\ndevices:\n  q: { channels: {} }\ninputs:\n  - from: q/x\n    to: sim/a\n"),
            Lines{"p.yaml:3:6: error: devices.q: missing required key 'driver' (e.g. driver: sim)"});
}

TEST(PanelLoader, DeviceNameWithSlash) {
  EXPECT_EQ(load_lines("panel: t\ndevices:\n  a/b: { driver: sim }\n"),
            Lines{"p.yaml:3:3: error: devices: a device name is not empty and has no '/', got 'a/b'"});
}

TEST(PanelLoader, DuplicateDeviceName) {
  EXPECT_EQ(load_lines("panel: t\ndevices:\n  q: { driver: sim }\n  q: { driver: sim }\n"),
            Lines{"p.yaml:4:3: error: devices: duplicate key 'q' (first at line 3); a key appears once in a mapping"});
}

TEST(PanelLoader, SimSectionKeys) {
  Diagnostics d;
  const auto cfg = test::loaded(std::string(kDevices) + "sim: { xplane: { host: 127.0.0.1 } }\n", d);
  ASSERT_TRUE(cfg.xplane);
  EXPECT_EQ((*cfg.xplane)["host"].Scalar(), "127.0.0.1");
  EXPECT_EQ(load_lines(std::string(kDevices) + "sim: { xplan: {} }\n"),
            Lines{"p.yaml:9:8: error: sim: unknown key 'xplan' (did you mean 'xplane'?); valid keys: xplane"});
}

TEST(PanelLoader, TwoInputsWritingOneDatarefNameBoth) {
  EXPECT_EQ(load_lines(std::string(kDevices) +
                       "inputs:\n"
                       "  - from: quadrant/axis.Z\n"
                       "    to: sim/a[0]\n"
                       "  - from: quadrant/button.3\n"
                       "    to: sim/a[0]\n"),
            Lines{"p.yaml:13:9: error: dataref sim/a[0] is written by two inputs: this one and the one at p.yaml:11:9; "
                  "a dataref has one writer"});
}

TEST(PanelLoader, TwoOutputsOnOneChannelNameBoth) {
  EXPECT_EQ(load_lines(std::string(kDevices) +
                       "outputs:\n"
                       "  - from: sim/a\n"
                       "    to: gauges/servo.0\n"
                       "  - from: sim/b\n"
                       "    to: gauges/servo.0\n"),
            Lines{"p.yaml:13:9: error: channel gauges/servo.0 is driven by two outputs: this one and the one at "
                  "p.yaml:11:9; a channel has one output"});
}

TEST(PanelLoader, EveryErrorOfTheFileInOneRun) {
  bool ok = true;
  EXPECT_EQ(load_lines(std::string(kDevices) +
                           "inputs:\n"
                           "  - from: quadrnt/axis.Z\n"
                           "    to: sim/a\n"
                           "outputs:\n"
                           "  - from: sim/a\n"
                           "    to: gauges/servo.0\n"
                           "    limits: [2000, 1000]\n"
                           "extra: 1\n",
                       &ok),
            (Lines{"p.yaml:10:11: error: inputs[0].from: no device named 'quadrnt' (did you mean 'quadrant'?); devices: "
                   "quadrant, gauges",
                   "p.yaml:15:13: error: outputs[0].limits: expected [low, high] in device units with low < high",
                   "p.yaml:16:1: error: panel file: unknown key 'extra'; valid keys: aircraft, animations, devices, inputs, "
                   "outputs, panel, share, sim, stop_within or web"}));
  EXPECT_FALSE(ok);
}

TEST(PanelLoader, MissingFile) {
  Diagnostics d;
  EXPECT_FALSE(load_panel("/nonexistent/panel.yaml", d));
  EXPECT_EQ(test::lines_of(d),
            Lines{"/nonexistent/panel.yaml: error: cannot open the panel file: No such file or directory"});
}

// The sample panel of the design, read into typed values.
TEST(PanelLoader, SamplePanelTypedValues) {
  Diagnostics d;
  auto cfg = load_panel(std::string(PB_SOURCE_DIR) + "/config/examples/c172-throttle.yaml", d);
  ASSERT_TRUE(cfg) << d.format();
  EXPECT_TRUE(d.empty()) << d.format();
  EXPECT_EQ(cfg->panel, "c172-throttle");
  ASSERT_EQ(cfg->devices.size(), 4u);
  EXPECT_EQ(cfg->devices[0].name, "quadrant");
  EXPECT_EQ(cfg->devices[0].driver, "sim");
  ASSERT_EQ(cfg->inputs.size(), 4u);
  const auto& throttle = cfg->inputs[0];
  EXPECT_EQ(throttle.kind, InputKind::axis);
  EXPECT_EQ(throttle.from.at(0).text(), "quadrant/axis.Z");
  EXPECT_EQ(throttle.to, "sim/cockpit2/engine/actuators/throttle_ratio[0]");
  EXPECT_EQ(throttle.axis.calibrate, (Points{{0, 0.0}, {1023, 1.0}}));
  EXPECT_DOUBLE_EQ(throttle.axis.deadzone, 0.01);
  EXPECT_DOUBLE_EQ(throttle.axis.smooth, 0.05);
  const auto& com = cfg->inputs[2];
  EXPECT_EQ(com.kind, InputKind::encoder);
  EXPECT_EQ(com.encoder.a->text(), "knobs/line.4");
  EXPECT_EQ(com.encoder.b->text(), "knobs/line.5");
  EXPECT_DOUBLE_EQ(com.encoder.step, 25);
  EXPECT_EQ(com.encoder.accel, (Points{{0, 1}, {20, 5}}));
  ASSERT_EQ(cfg->animations.size(), 1u);
  EXPECT_EQ(cfg->animations[0].name, "rpm");
  ASSERT_EQ(cfg->outputs.size(), 1u);
  const auto& servo = cfg->outputs[0];
  EXPECT_EQ(servo.source, OutputSource::rotation);
  EXPECT_EQ(servo.animation, "rpm");
  EXPECT_EQ(servo.to.text(), "gauges/servo.0");
  EXPECT_EQ(servo.calibrate, (Points{{0, 1000}, {270, 2000}}));
  ASSERT_TRUE(servo.limits);
  EXPECT_EQ(*servo.limits, std::make_pair(900.0, 2100.0));
  EXPECT_DOUBLE_EQ(servo.slew, 360);
  EXPECT_DOUBLE_EQ(servo.deadband, 0.1);
  EXPECT_EQ(servo.park, std::optional<double>(0));
  EXPECT_TRUE(cfg->datarefs->find("sim/cockpit/radios/com1_freq_hz"));
}

}  // namespace
}  // namespace pb::config
