// Named panel files in fixtures/: each valid one passes what `check` does (load + build) with
// no diagnostic; each invalid one gives exactly its messages. The schema test
// (schema/check_schema.py) reads the same files.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include "daemon/runtime/panel_runtime.hpp"
#include "daemon/validate/panel_check.hpp"
#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::Lines;

const std::string kFixtures = std::string(PB_SOURCE_DIR) + "/tests/config/fixtures/";

struct Checked {
  bool ok = false;
  Lines lines;
};

Checked check_file(const std::string& path) {
  Diagnostics d;
  Checked c;
  if (auto cfg = load_panel(path, d)) {  // what run_check does, without printing
    boost::asio::io_context loop;
    c.ok = daemon::check_panel(*cfg, loop, d).runtime != nullptr && !d.has_errors();
  }
  c.lines = test::lines_of(d);
  return c;
}

// The messages of fixtures/invalid/NAME.yaml, each prefixed with the file's path.
void expect_invalid(const std::string& name, const Lines& messages) {
  const std::string path = kFixtures + "invalid/" + name + ".yaml";
  Lines expected;
  for (const auto& m : messages) expected.push_back(path + ":" + m);
  const auto c = check_file(path);
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.lines, expected);
}

TEST(ValidFixture, Minimal) {
  const auto c = check_file(kFixtures + "valid/minimal.yaml");
  EXPECT_TRUE(c.ok);
  EXPECT_EQ(c.lines, Lines{});
}

TEST(ValidFixture, EveryKey) {
  const auto c = check_file(kFixtures + "valid/every-key.yaml");
  EXPECT_TRUE(c.ok);
  EXPECT_EQ(c.lines, Lines{});
}

TEST(InvalidFixture, SyntaxError) {
  expect_invalid("syntax-error", {"7:4: error: YAML syntax: inconsistent indentation: 3 spaces here; indent it 4 "
                                  "spaces, like 'from:' on line 6"});
}

TEST(InvalidFixture, UnknownTopKey) {
  expect_invalid("unknown-top-key", {"5:1: error: panel file: unknown key 'output' (did you mean 'outputs'?); valid "
                                     "keys: aircraft, animations, devices, inputs, outputs, panel, share, sim, stop_within or web"});
}

TEST(InvalidFixture, UnknownInputKey) {
  expect_invalid("unknown-input-key",
                 {"8:5: error: inputs[0]: unknown key 'deadzon' (did you mean 'deadzone'?); valid keys: calibrate, "
                  "centre, curve, deadzone, deadzone_ends, from, invert, min_change, mode, smooth or to"});
}

TEST(InvalidFixture, BadDataref) {
  expect_invalid("bad-dataref", {"7:9: error: inputs[0].to: 'sim/y[-1]' is not a dataref name: an array index is a "
                                 "whole number 0 or more, as in name[3]"});
}

TEST(InvalidFixture, OutOfRange) {
  expect_invalid("out-of-range", {"8:13: error: inputs[0].smooth: 100 is out of range; valid: from 0 to 60"});
}

TEST(InvalidFixture, UnknownGenerator) {
  expect_invalid("unknown-generator", {"7:22: error: devices.box.channels.x.generate: unknown value 'sinewave'; valid: "
                                       "none, silent, constant, steps, ramp, sine, square or noise"});
}

TEST(InvalidFixture, UnknownSimChannel) {
  expect_invalid("unknown-sim-channel", {"9:11: error: device box (sim) has no input channel 'axis.X'; declare it "
                                         "under channels: (declared: axis.Z)"});
}

TEST(InvalidFixture, TwoWriters) {
  expect_invalid("two-writers", {"8:9: error: dataref sim/cockpit2/switches/landing_lights_on is written by two "
                                 "inputs: this one and the one at " +
                                 kFixtures + "invalid/two-writers.yaml:6:9; a dataref has one writer"});
}

TEST(InvalidFixture, AnimObj8Error) {
  expect_invalid("anim-obj8-error", {"10:30: error: animations.needle: expected angle: ANIM_rotate_key value angle "
                                     "takes 2 numbers, got 1"});
}

TEST(InvalidFixture, EncoderMissingB) {
  expect_invalid("encoder-missing-b", {"6:14: error: inputs[0].encoder: an encoder has two quadrature lines (a: and "
                                       "b:) or two buttons (up: and down:)"});
}

TEST(InvalidFixture, ModeTypo) {
  expect_invalid("mode-typo", {"8:11: error: inputs[0].mode: unknown value 'momentry' (did you mean 'momentary'?); "
                               "valid: axis, momentary, toggle or hysteresis"});
}

TEST(InvalidFixture, ThreeErrors) {
  expect_invalid("three-errors",
                 {"3:8: error: panel: 'three errors' is not a valid panel name: use letters, digits, '-' and '_' (it "
                  "names the systemd instance)",
                  "7:11: error: inputs[0].from: no device named 'bx' (did you mean 'box'?); devices: box",
                  "12:13: error: outputs[0].limits: expected [low, high] in device units with low < high"});
}

TEST(InvalidFixture, HardwareKeysOfTheGpioPca9685AndStepperFamilies) {
  expect_invalid("hardware-keys",
                 {"8:31: error: devices.pi.inputs.gear.bias: unknown value 'pullup' (did you mean 'pull-up'?); valid: "
                  "as-is, disable, pull-up or pull-down",
                  "12:16: error: devices.servos.frequency: frequency 2000 Hz at oscillator 25000000 Hz is out of range: "
                  "PRE_SCALE must be 3..255, which allows 24..1743 Hz",
                  "17:41: error: devices.needles.motors.vsi.preset: unknown value 'x27'; valid: x27.168 or x25.168"});
}

TEST(InvalidFixture, TheKeysOfTheHidModbusAndCanFamilies) {
  expect_invalid("hid-modbus-can-keys",
                 {"6:47: error: devices.stick.match: unknown key 'prodct'; valid keys: interface, path, pid, serial, "
                  "usage, usage_page or vid",
                  "11:31: error: devices.io.channels[0].table: unknown value 'holdings' (did you mean 'holding'?); "
                  "valid: coil, discrete, input or holding",
                  "16:71: error: devices.bus.signals[0].byte_order: unknown value 'big'; valid: intel or motorola"});
}

TEST(InvalidFixture, DecimalVid) {
  expect_invalid("decimal-vid", {"5:38: error: devices.nano.match.vid: 2341 is a decimal number here (0x0925); ids are "
                                 "hex as lsusb prints them: write vid: 0x2341 (or \"2341\"), or vid: 0x0925 if "
                                 "decimal 2341 is meant"});
}

TEST(InvalidFixture, BlockNameTypo) {
  expect_invalid("block-name-typo",
                 {"7:48: error: animations.asi.block: unknown key 'nam' (did you mean 'name'?); valid keys: dataref, "
                  "line, name or tris",
                  "8:48: error: animations.clock.block: no block or object is named \"Clock face\" (did you mean "
                  "\"Clock Face\"?); its blocks:\n"
                  "  line 25 \"Airspeed Empty\": reads sim/cockpit2/gauges/indicators/airspeed_kts_pilot; rotation "
                  "about [0, 1, 0]: -300 to 0 degrees over keys 0 to 200\n"
                  "  line 41 \"Attitude Empty\": reads sim/cockpit2/gauges/indicators/roll_AHARS_deg_pilot, "
                  "sim/cockpit2/gauges/indicators/pitch_AHARS_deg_pilot; rotation about [0, 0, 1]: -90 to 90 degrees "
                  "over keys -90 to 90; rotation about [1, 0, 0]: -30 to 30 degrees over keys -30 to 30\n"
                  "  line 54 \"Clock Face\": reads sim/time/local_time_sec; nothing moves"});
}

TEST(InvalidFixture, XplanePort) {
  expect_invalid("xplane-port", {"4:31: error: sim.xplane.port: 0 is out of range; valid: from 1 to 65535"});
}

}  // namespace
}  // namespace pb::config
