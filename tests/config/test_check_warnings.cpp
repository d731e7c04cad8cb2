// The warnings of `check`: a valid panel that would not do what its author expects. Each is
// FILE:LINE:COL: warning: ..., with a hint; `check` exits 0 with them (2 with --strict).
#include <gtest/gtest.h>

#include "check_lines.hpp"

namespace pb::config {
namespace {

using test::Lines;

// Devices of these tests: a sim throttle (axis.Z sine, button.3 square), sim gauges, a PCA9685
// at 50 Hz and one at 500 Hz, a stepper with a 315-degree motor. 10 lines; a test's own lines
// start at line 11.
const std::string kHead =
    "panel: t\n"                                                                             // 1
    "devices:\n"                                                                             // 2
    "  quadrant: { driver: sim, channels: { axis.Z: { generate: sine }, button.3: { generate: square } } }\n"  // 3
    "  gauges: { driver: sim }\n"                                                            // 4
    "  servos: { driver: pca9685, bus: 1 }\n"                                                // 5
    "  fast: { driver: pca9685, bus: 1, address: 0x41, frequency: 500 }\n"                   // 6
    "  steppers:\n"                                                                          // 7
    "    driver: stepper\n"                                                                  // 8
    "    chip: gpiochip0\n"                                                                  // 9
    "    motors: { vsi: { step: 17, dir: 27, preset: x27.168 } }\n";                         // 10
const std::string kSim = "sim:\n  xplane: { host: auto }\n";

TEST(CheckWarnings, AValidPanelWithASimLinkHasNone) {
  EXPECT_EQ(test::check_lines(kHead + kSim +
                              "inputs:\n  - { from: quadrant/button.3, command: sim/lights/landing_lights_toggle }\n"
                              "outputs:\n  - { from: sim/cockpit2/gauges/indicators/airspeed_kts_pilot, to: servos/servo.0,"
                              " calibrate: [[0, 1000], [200, 2000]] }\n"),
            Lines{});
}

TEST(CheckWarnings, AnOutputNothingFeedsWithoutASimSection) {
  EXPECT_EQ(test::check_lines(kHead +
                              "outputs:\n"                                                         // 11
                              "  - from: sim/cockpit2/gauges/indicators/airspeed_kts_pilot\n"      // 12
                              "    to: servos/servo.0\n"                                           // 13
                              "    park: 1000\n"),                                                 // 14
            Lines{"p.yaml:12:11: warning: outputs[0].from: nothing feeds "
                  "sim/cockpit2/gauges/indicators/airspeed_kts_pilot: no input writes it and the panel has no sim: "
                  "section, so this output stays at its park value; add sim: { xplane: { host: auto } } (the X-Plane "
                  "link) to read it from X-Plane, or an input with to: sim/cockpit2/gauges/indicators/airspeed_kts_pilot"});
  // A block's datarefs count: the ones that move what the output reads.
  EXPECT_EQ(test::check_lines(kHead +
                              "inputs:\n  - { from: quadrant/axis.Z, to: sim/a }\n"                // 11, 12
                              "animations:\n  n: { anim: \"ANIM_begin\\nANIM_rotate 0 0 1 0 90 0 1 sim/a\\nANIM_trans 0 0 0 "
                              "1 0 0 0 1 sim/b\\nANIM_end\" }\n"                                   // 13, 14
                              "outputs:\n  - { from: n.rotation, to: gauges/n }\n"                 // 15, 16
                              "  - { from: n.translation, to: gauges/t }\n"),                      // 17
            Lines{"p.yaml:17:13: warning: outputs[1].from: nothing feeds sim/b: no input writes it and the panel has no "
                  "sim: section, so this output never moves; add sim: { xplane: { host: auto } } (the X-Plane link) to "
                  "read it from X-Plane, or an input with to: sim/b"});
}

TEST(CheckWarnings, ACommandWithoutASimLink) {
  EXPECT_EQ(test::check_lines(kHead + "inputs:\n  - from: quadrant/button.3\n    command: sim/lights/landing_lights_toggle\n"),
            Lines{"p.yaml:13:14: warning: inputs[0].command: sim/lights/landing_lights_toggle is never sent: commands "
                  "go to X-Plane and the panel has no sim: section; add sim: { xplane: { host: auto } } (the X-Plane "
                  "link)"});
}

// hold: true needs the Web API; over UDP the command fires once per press (issue 24).
TEST(CheckWarnings, AHeldCommandWithoutTheWebApiFiresOnce) {
  const std::string input = "inputs:\n  - { from: quadrant/button.3, command: sim/starters/engage_starter_1, hold: true }\n";
  EXPECT_EQ(test::check_lines(kHead + kSim + input),  // sim 11-12, inputs 13-14
            Lines{"p.yaml:14:78: warning: inputs[0].hold: sim/starters/engage_starter_1 cannot be held over UDP: X-Plane's "
                  "UDP protocol fires a command once, so it fires once on each press; add web: { url: "
                  "\"http://127.0.0.1:8086\" } under sim: xplane: (X-Plane's Web API, 12.1.4 or newer, holds it while the "
                  "button is pressed)"});
  EXPECT_EQ(test::check_lines(kHead + "sim:\n  xplane: { host: auto, web: { url: \"http://127.0.0.1:8086\" } }\n" + input),
            Lines{});
}

TEST(CheckWarnings, AircraftWithoutASimLink) {
  EXPECT_EQ(test::check_lines(kHead +
                              "animations:\n  asi: { anim: \"ANIM_begin\\nANIM_rotate 0 0 1 0 90 0 1 sim/a\\nANIM_end\" }\n"
                              "aircraft:\n  SR22:\n    asi: { anim: \"ANIM_begin\\nANIM_rotate 0 0 1 0 90 0 2 sim/a\\nANIM_end\" }\n"
                              "inputs:\n  - { from: quadrant/axis.Z, to: sim/a }\n"
                              "outputs:\n  - { from: asi.rotation, to: gauges/n }\n"),
            Lines{"p.yaml:14:3: warning: aircraft: the animations of SR22 follow the aircraft X-Plane has loaded, and the "
                  "panel has no sim: section: the outputs they change rest at park; add sim: { xplane: { host: auto } } "
                  "(the X-Plane link tells the aircraft, acf_ICAO)"});
}

TEST(CheckWarnings, ASwitchOrACommandOnAnAnalogAxis) {
  EXPECT_EQ(test::check_lines(kHead + kSim +
                              "inputs:\n"
                              "  - { from: quadrant/axis.Z, to: sim/cockpit2/switches/landing_lights_on, mode: toggle }\n"
                              "  - { from: quadrant/axis.Z, command: sim/flight_controls/flaps_down }\n"
                              "  - { from: quadrant/axis.Z, to: sim/h, mode: hysteresis, hysteresis: [0.4, 0.6] }\n"),
            (Lines{"p.yaml:14:13: warning: inputs[0].from: quadrant/axis.Z is an analog channel: as a toggle switch it is "
                   "on at every value but 0; switch it at a level: mode: hysteresis with hysteresis: [off_below, "
                   "on_above]",
                   "p.yaml:15:13: warning: inputs[1].from: quadrant/axis.Z is an analog channel: the command fires each "
                   "time it leaves 0, not at a level; bind the command to a button channel (or switch a dataref with "
                   "mode: hysteresis)"}));
}

TEST(CheckWarnings, OutputLimitsPastWhatTheDeviceCanTake) {
  EXPECT_EQ(test::check_lines(kHead + kSim +
                              "outputs:\n"                                                               // 13
                              "  - { from: sim/a, to: fast/servo.0, limits: [1000, 2100] }\n"            // 14
                              "  - { from: sim/b, to: servos/servo.0, calibrate: [[0, 0], [1, 25000]] }\n"  // 15
                              "  - { from: sim/c, to: steppers/vsi, calibrate: [[0, -10], [1, 315]] }\n"  // 16
                              "  - { from: sim/d, to: servos/servo.1, limits: [1000, 2000] }\n"),        // 17
            // The prescaler rounds: 500 Hz is 508.6 Hz on the chip, 50 Hz is 50.03 Hz.
            (Lines{"p.yaml:14:46: warning: outputs[0].limits: [1000, 2100] reach past what fast/servo.0 can take: a "
                   "PCA9685 pulse is shorter than its period, 1966 us at 508.6 Hz; keep the device units within 0 to "
                   "1965.6",
                   "p.yaml:15:51: warning: outputs[1].calibrate: reaches 0, 25000 past what servos/servo.0 can take: a "
                   "PCA9685 pulse is shorter than its period, 19988 us at 50.03 Hz; keep the device units within 0 to "
                   "19983.6",
                   "p.yaml:16:49: warning: outputs[2].calibrate: reaches -10, 315 past what steppers/vsi can take: motor "
                   "vsi turns 0 to 315 degrees (its range); keep the device units within 0 to 315"}));
}

TEST(CheckWarnings, AnOutputOnAnInputOnlyChannel) {
  EXPECT_EQ(test::check_lines(kHead + kSim + "outputs:\n  - { from: sim/a, to: quadrant/axis.Z }\n"),
            Lines{"p.yaml:14:24: warning: outputs[0].to: quadrant/axis.Z is an input channel of quadrant: what this "
                  "output writes there goes nowhere; name one of the device's output channels"});
  // A HID device's axes and buttons are inputs by their names (nothing is opened to know).
  EXPECT_EQ(test::check_lines("panel: t\ndevices:\n  stick: { driver: hid, match: { vid: 0x068e } }\n" + kSim +
                              "outputs:\n  - { from: sim/a, to: stick/button.3 }\n"),
            Lines{"p.yaml:7:24: warning: outputs[0].to: stick/button.3 is an input channel of stick: what this output "
                  "writes there goes nowhere; name one of the device's output channels"});
}

}  // namespace
}  // namespace pb::config
