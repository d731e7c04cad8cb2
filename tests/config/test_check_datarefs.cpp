// `check --datarefs FILE` and `sim: { xplane: { datarefs: FILE } }`: every dataref of the panel
// against X-Plane's DataRefs.txt (fixtures/datarefs/DataRefs.txt, an excerpt written in its
// format: the version line, tab-separated fields, arrays, a line with runs of spaces, a line
// without description, a CRLF line).
#include <gtest/gtest.h>

#include "daemon/validate/check_datarefs.hpp"
#include "dataref/datarefs_file.hpp"
#include "panel_text.hpp"
#include "run_panelbridge.hpp"

namespace pb::config {
namespace {

using test::Lines;

const std::string kDir = std::string(PB_SOURCE_DIR) + "/tests/config/fixtures/datarefs/";

TEST(DatarefsFile, ReadsXPlanesFormat) {
  Diagnostics d;
  const auto f = DatarefsFile::parse(test::slurp(kDir + "DataRefs.txt"), "DataRefs.txt", d);
  ASSERT_TRUE(f);
  EXPECT_TRUE(d.empty()) << d.format();
  EXPECT_EQ(f->version(), "2 1208 Tue Nov 14 10:17:26 2023");
  EXPECT_EQ(f->all().size(), 24u);
  const auto* t = f->find("sim/cockpit2/engine/actuators/throttle_ratio");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->type, "float[16]");
  EXPECT_EQ(t->array_size, 16);
  EXPECT_TRUE(t->writable);
  EXPECT_EQ(t->units, "ratio");
  const auto* rpm = f->find("sim/cockpit2/engine/indicators/engine_speed_rpm");  // spaces, not tabs
  ASSERT_TRUE(rpm);
  EXPECT_FALSE(rpm->writable);
  EXPECT_EQ(rpm->array_size, 16);
  ASSERT_TRUE(f->find("sim/cockpit2/gauges/indicators/altitude_ft_pilot"));  // no description
  ASSERT_TRUE(f->find("sim/cockpit2/switches/navigation_lights_on"));       // CRLF
  EXPECT_EQ(f->find("sim/aircraft/view/acf_tailnum")->array_size, 40);      // byte[40]
}

TEST(DatarefsFile, OddLinesAreSkippedAndNoDatarefsIsAnError) {
  Diagnostics d;
  const auto f = DatarefsFile::parse("2 1208\nsim/a\tfloat\ty\tratio\nsim/b\tfloat[x]\ty\nsim/c\tint\tmaybe\n", "D.txt", d);
  ASSERT_TRUE(f);
  EXPECT_EQ(test::lines_of(d),
            (Lines{"D.txt:3:1: warning: not a DataRefs.txt line (expected NAME TYPE y|n UNITS DESCRIPTION), skipped",
                   "D.txt:4:1: warning: not a DataRefs.txt line (expected NAME TYPE y|n UNITS DESCRIPTION), skipped"}));
  Diagnostics e;
  EXPECT_FALSE(DatarefsFile::parse("panel: x\ndevices: {}\n", "panel.yaml", e));
  EXPECT_EQ(test::lines_of(e).back(),
            "panel.yaml: error: has no datarefs: expected X-Plane's DataRefs.txt (Resources/plugins/DataRefs.txt), "
            "lines of NAME TYPE y|n UNITS DESCRIPTION");
}

// In the order of the file, each with its source line (the snippet's too).
TEST(CheckDatarefs, UnknownNotWritableAndIndicesOutOfRange) {
  const std::string f = kDir + "typos.yaml";
  auto r = test::run_panelbridge({"check", f});
  EXPECT_EQ(r.exit, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            f + ":14:9: error: inputs[0].to: index 16 is past the end of sim/cockpit2/engine/actuators/throttle_ratio, a "
                "float[16] (indices 0 to 15)\n"
                "   14 |     to: sim/cockpit2/engine/actuators/throttle_ratio[16]\n"
                "      |         ^\n" +
                f + ":16:9: error: inputs[1].to: sim/cockpit2/autopilot/servos_on is not writable (DataRefs.txt says n): "
                    "X-Plane ignores what this input writes\n"
                    "   16 |     to: sim/cockpit2/autopilot/servos_on\n"
                    "      |         ^\n"
                    "hint: look for a writable dataref that does this, or a command (Commands.txt)\n" +
                f + ":22:41: error: animations.rpm: sim/cockpit2/engine/indicators/engine_speed_rmp is not in "
                    "DataRefs.txt (did you mean 'sim/cockpit2/engine/indicators/engine_speed_rpm'?)\n"
                    "   22 |         ANIM_rotate 0 0 -1 0 270 0 3500 sim/cockpit2/engine/indicators/engine_speed_rmp[0]\n"
                    "      |                                         ^\n" +
                f + ":27:11: error: outputs[1].from: sim/cockpit2/switches/landing_lights_on is not an array (int in "
                    "DataRefs.txt)\n"
                    "   27 |   - from: sim/cockpit2/switches/landing_lights_on[0]\n"
                    "      |           ^\n"
                    "hint: write sim/cockpit2/switches/landing_lights_on\n" +
                f + ":29:11: warning: outputs[2].from: sim/cockpit2/electrical/bus_volts is an array (float[6]); without "
                    "[i] only its first element is used\n"
                    "   29 |   - from: sim/cockpit2/electrical/bus_volts\n"
                    "      |           ^\n"
                    "hint: name the element: sim/cockpit2/electrical/bus_volts[0]\n" +
                f + ": invalid (4 errors)\n");
}

TEST(CheckDatarefs, TheCommandLineFileWinsAndAMissingOneIsAnError) {
  const std::string panel = std::string(PB_SOURCE_DIR) + "/config/examples/pi-cockpit.yaml";
  auto ok = test::run_panelbridge({"check", "--datarefs", kDir + "DataRefs.txt", panel});
  EXPECT_EQ(ok.exit, 0) << ok.err;
  EXPECT_EQ(ok.err, "");
  auto missing = test::run_panelbridge({"check", "--datarefs", kDir + "nothere.txt", panel});
  EXPECT_EQ(missing.exit, 2);
  EXPECT_EQ(missing.err, kDir + "nothere.txt: error: " + kDir +
                             "nothere.txt: cannot open the DataRefs.txt file: No such file or directory\n"
                             "hint: give X-Plane's Resources/plugins/DataRefs.txt\n" +
                             panel + ": invalid (1 error)\n");
}

TEST(CheckDatarefs, PluginDatarefsAreNotChecked) {
  // laminar/c172/... is a plugin's (not in DataRefs.txt); a name outside sim/ close to a sim/
  // one is a warning.
  Diagnostics d;
  const auto cfg = test::loaded(std::string(test::kDevices) +
      "inputs:\n  - { from: quadrant/axis.Z, to: laminar/c172/throttle }\n"
      "  - { from: quadrant/button.3, to: sin/cockpit2/switches/landing_lights_on }\n", d);
  daemon::check_datarefs(cfg, kDir + "DataRefs.txt", {"p.yaml", 0, 0}, d);
  EXPECT_EQ(test::lines_of(d),
            Lines{"p.yaml:11:36: warning: inputs[1].to: sin/cockpit2/switches/landing_lights_on is not in DataRefs.txt "
                  "(did you mean 'sim/cockpit2/switches/landing_lights_on'?); a plugin's datarefs are not in "
                  "DataRefs.txt; if this is one, ignore this"});
}

// A byte[N] dataref is a text: %s, and no more than N bytes read; %s on a number is refused.
TEST(CheckDatarefs, TextDatarefsTakePercentSAndNumbersDoNot) {
  Diagnostics d;
  const auto cfg = test::loaded(std::string(test::kDevices) +
      "outputs:\n"
      "  - { from: sim/aircraft/view/acf_tailnum, to: gauges/lamp.0, format: \"%d\" }\n"
      "  - { from: sim/cockpit/radios/com1_freq_hz, to: gauges/lamp.0, format: \"%s\" }\n"
      "  - { from: sim/aircraft/view/acf_tailnum, to: gauges/lamp.0, format: \"%s\", length: 41 }\n"
      "  - { from: \"sim/aircraft/view/acf_tailnum[0]\", to: gauges/lamp.0, format: \"%d\" }\n"
      "  - { to: gauges/lamp.0, format: \"{sim/aircraft/view/acf_tailnum:%-8s} {sim/cockpit/radios/com1_freq_hz}\" }\n", d);
  daemon::check_datarefs(cfg, kDir + "DataRefs.txt", {"p.yaml", 0, 0}, d);
  EXPECT_EQ(test::lines_of(d),
            (Lines{"p.yaml:10:71: error: outputs (%d -> gauges/lamp.0): sim/aircraft/view/acf_tailnum is a text (byte[40] in "
                   "DataRefs.txt); a number format shows only dashes; show it with %s, e.g. format: \"%s\" (or one byte as a "
                   "number: sim/aircraft/view/acf_tailnum[0])",
                   "p.yaml:11:73: error: outputs (%s -> gauges/lamp.0): sim/cockpit/radios/com1_freq_hz is a number (int in "
                   "DataRefs.txt); %s shows a text dataref (byte[N]); show it with a number format, e.g. \"%g\" or \"%07.3f\"",
                   "p.yaml:12:85: error: outputs (%s -> gauges/lamp.0): length 41 is more than sim/aircraft/view/acf_tailnum "
                   "holds (byte[40]); write length: 40"}));
}

}  // namespace
}  // namespace pb::config
