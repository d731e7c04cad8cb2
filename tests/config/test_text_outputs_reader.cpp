// The outputs: entries with `format:` (text outputs): a dataref and a printf format, or a
// template of {dataref:format} fields (a list: one line each), `park:` text, and what is not
// valid, with FILE:LINE:COL.
#include <gtest/gtest.h>

#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::Lines;

// kDevices (1-8), then "outputs:" (9), the given lines from line 10.
std::string panel(const std::string& lines) { return std::string(test::kDevices) + "outputs:\n" + lines; }

std::optional<PanelConfig> load(const std::string& lines, Lines* messages = nullptr) {
  Diagnostics d;
  auto cfg = load_panel_text(panel(lines), "p.yaml", d);
  if (messages) *messages = test::lines_of(d);
  return cfg;
}

TEST(TextOutputsReader, ADatarefThroughAPrintfFormat) {
  Lines m;
  auto cfg = load("  - { from: sim/com1, to: gauges/lamp.0, format: \"%07.3f\", calibrate: [[0, 0], [1000, 1]], park: \"----\" }\n", &m);
  ASSERT_TRUE(cfg) << m.front();
  ASSERT_EQ(cfg->text_outputs.size(), 1u);
  EXPECT_TRUE(cfg->outputs.empty());
  const auto& t = cfg->text_outputs[0];
  EXPECT_EQ(t.to.text(), "gauges/lamp.0");
  ASSERT_EQ(t.text.fields.size(), 1u);
  EXPECT_EQ(t.text.fields[0].dataref, "sim/com1");
  EXPECT_EQ(t.text.fields[0].format.precision, 3);
  EXPECT_EQ(t.calibrate.size(), 2u);
  EXPECT_EQ(t.park, "----");
  EXPECT_EQ(t.label, "%07.3f -> gauges/lamp.0");
  EXPECT_TRUE(cfg->datarefs->find("sim/com1"));
}

TEST(TextOutputsReader, TemplatesAndLines) {
  Lines m;
  auto cfg = load(
      "  - to: gauges/lamp.0\n"
      "    format: [\"COM1 {sim/cockpit2/radios/actuators/com1_frequency_hz_833*0.001:%07.3f}\", \"HDG {sim/hdg:%03.0f}\"]\n",
      &m);
  ASSERT_TRUE(cfg) << m.front();
  const auto& t = cfg->text_outputs.at(0);
  ASSERT_EQ(t.text.fields.size(), 2u);
  const std::optional<double> v[] = {118250.0, 7.0};
  EXPECT_EQ(render_template(t.text, v), "COM1 118.250\nHDG 007");
  EXPECT_TRUE(cfg->datarefs->find("sim/hdg"));
}

// A text (byte) dataref: %s, its length read over UDP (default 40), in templates too.
TEST(TextOutputsReader, ATextDatarefWithItsLength) {
  Lines m;
  auto cfg = load("  - { from: sim/aircraft/view/acf_ICAO, to: gauges/lamp.0, format: \"ICAO %-4s\", length: 8 }\n"
                  "  - { to: gauges/lamp.0, format: \"NAV {sim/nav_id:%s} {sim/hdg:%03.0f}\" }\n",
                  &m);
  ASSERT_TRUE(cfg) << m.front();
  ASSERT_EQ(cfg->text_outputs.size(), 2u);
  EXPECT_TRUE(cfg->text_outputs[0].shows_text());
  EXPECT_EQ(cfg->text_outputs[0].length, 8);
  EXPECT_EQ(cfg->text_outputs[0].length_pos.line, 10);
  EXPECT_TRUE(cfg->text_outputs[1].shows_text());
  EXPECT_EQ(cfg->text_outputs[1].length, TextOutputSpec::kDefaultTextLength);
  const std::vector<FieldValue> v{std::string("KBOS"), 7.0};
  EXPECT_EQ(render_template(cfg->text_outputs[1].text, v), "NAV KBOS 007");
}

TEST(TextOutputsReader, WhatIsNotValidSaysWhereAndWhy) {
  EXPECT_EQ(test::load_lines(panel("  - { from: sim/x, to: gauges/lamp.0, format: \"%+s\" }\n")),
            Lines{"p.yaml:10:47: error: outputs[0].format: %s does not take the flag '+': a text takes '-' (left-justify), a width and a precision (the most bytes shown), e.g. %-8s or %.3s"});
  EXPECT_EQ(test::load_lines(panel("  - { from: sim/x, to: gauges/lamp.0, format: \"%d\", length: 8 }\n")),
            Lines{"p.yaml:10:61: error: outputs[0].length: length is for a text dataref shown with %s (e.g. format: \"%s\"); this output shows numbers"});
  EXPECT_EQ(test::load_lines(panel("  - { from: sim/x, to: gauges/lamp.0, format: \"%s\", calibrate: [[0, 0], [1, 2]] }\n")),
            Lines{"p.yaml:10:64: error: outputs[0].calibrate: calibrate maps a number; a text dataref (%s) is shown as it is"});
  EXPECT_EQ(test::load_lines(panel("  - { to: gauges/lamp.0, format: \"ALT {sim/alt:%5.0f\" }\n")),
            Lines{"p.yaml:10:34: error: outputs[0].format: '{' without its '}' (a field is {DATAREF:FORMAT}; '{{' is a brace) (at character 5 of the format)"});
  EXPECT_EQ(test::load_lines(panel("  - { to: gauges/lamp.0, format: \"{not a dataref}\" }\n")),
            (Lines{"p.yaml:10:34: error: outputs[0].format: 'not a dataref' is not a dataref name: a dataref name has no spaces or control characters"}));
  EXPECT_EQ(test::load_lines(panel("  - { from: sim/x, to: gauges/lamp.0, format: \"%d\", slew: 5 }\n")),
            Lines{"p.yaml:10:59: error: outputs[0].slew: slew is for numeric outputs; a text output (format:) takes from, to, format, calibrate, park and length (and shows dashes while a value is unknown or stale, never an old number)"});
  EXPECT_EQ(test::load_lines(panel("  - { to: gauges/lamp.0, format: \"{sim/x}\", calibrate: [[0, 0], [1, 2]] }\n")),
            Lines{"p.yaml:10:56: error: outputs[0].calibrate: calibrate goes with from: (a template scales a field with {DATAREF*FACTOR:FORMAT})"});
  EXPECT_EQ(test::load_lines(panel("  - { to: gauges/lamp.0, format: \"{sim/x}\", prak: x }\n")),
            Lines{"p.yaml:10:45: error: outputs[0]: unknown key 'prak' (did you mean 'park'?); valid keys: calibrate, format, from, length, park or to"});
  EXPECT_EQ(test::load_lines(panel("  - { to: gauges/nope.0, format: \"{sim/x}\" }\n")).size(), 0u);  // channels are bound at build
}

}  // namespace
}  // namespace pb::config
