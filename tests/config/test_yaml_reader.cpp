// MapReader: every conversion reports once, at the node's FILE:LINE:COL, with what is valid;
// keys never read are errors with a suggestion; keys given twice are errors.
#include <gtest/gtest.h>

#include "config/yaml_reader.hpp"
#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::Lines;
using test::lines_of;

struct Read {
  Diagnostics diags;
  YAML::Node root;
  MapReader reader;
  explicit Read(const std::string& yaml, const std::string& path = "s")
      : root(YAML::Load(yaml)), reader(root, "f.yaml", diags, path) {}
  Lines lines() const { return lines_of(diags); }
};

TEST(YamlReader, PositionsAreOneBased) {
  auto n = YAML::Load("a: 1\nbb:\n  c: 2\n");
  const auto p = pos_of(n["bb"]["c"], "f.yaml");
  EXPECT_EQ(p.line, 3);
  EXPECT_EQ(p.column, 6);
  EXPECT_EQ(pos_of(YAML::Node(), "f.yaml").line, 0);  // absent: position unknown
}

TEST(YamlReader, NumberExpectedGotText) {
  Read r("k: abc\n");
  EXPECT_FALSE(r.reader.number("k"));
  EXPECT_EQ(r.lines(), Lines{"f.yaml:1:4: error: s.k: expected a number, got 'abc'"});
}

TEST(YamlReader, NumberOfAListNamesTheList) {
  Read r("k: [1, 2]\n");
  EXPECT_FALSE(r.reader.number("k"));
  EXPECT_EQ(r.lines(), Lines{"f.yaml:1:4: error: s.k: expected a number, got a list"});
}

TEST(YamlReader, NumberAcceptsSignAndHex) {
  Read r("a: +2.5\nb: 0x1F\nc: -1e3\n");
  EXPECT_EQ(r.reader.number("a"), 2.5);
  EXPECT_EQ(r.reader.number("b"), 31.0);
  EXPECT_EQ(r.reader.number("c"), -1000.0);
  EXPECT_TRUE(r.diags.empty());
}

TEST(YamlReader, OutOfRangeSaysTheRange) {
  Read r("a: 7\nb: -1\nc: 30\n");
  EXPECT_FALSE(r.reader.number("a", Need::optional, 0.05, 5.0));
  EXPECT_FALSE(r.reader.number("b", Need::optional, 0.0));
  EXPECT_FALSE(r.reader.number("c", Need::optional, std::nullopt, 20.0));
  EXPECT_EQ(r.lines(), (Lines{"f.yaml:1:4: error: s.a: 7 is out of range; valid: from 0.05 to 5",
                              "f.yaml:2:4: error: s.b: -1 is out of range; valid: 0 or more",
                              "f.yaml:3:4: error: s.c: 30 is out of range; valid: 20 or less"}));
}

TEST(YamlReader, IntegerRejectsFractionsAndRange) {
  Read r("a: 2.5\nb: 70000\nc: 12\n");
  EXPECT_FALSE(r.reader.integer("a"));
  EXPECT_FALSE(r.reader.integer("b", Need::optional, 1, 65535));
  EXPECT_EQ(r.reader.integer("c", Need::optional, 1, 65535), 12);
  EXPECT_EQ(r.lines(), (Lines{"f.yaml:1:4: error: s.a: expected a whole number, got 2.5",
                              "f.yaml:2:4: error: s.b: 70000 is out of range; valid: from 1 to 65535"}));
}

TEST(YamlReader, BooleanWords) {
  Read r("a: yes\nb: off\nc: maybe\n");
  EXPECT_EQ(r.reader.boolean("a"), true);
  EXPECT_EQ(r.reader.boolean("b"), false);
  EXPECT_FALSE(r.reader.boolean("c"));
  EXPECT_EQ(r.lines(), Lines{"f.yaml:3:4: error: s.c: expected true or false, got 'maybe'"});
}

TEST(YamlReader, ChoiceUnknownSuggestsAndListsValid) {
  Read r("g: sinn\n");
  EXPECT_FALSE(r.reader.choice("g", {"sine", "square", "ramp"}));
  EXPECT_EQ(r.lines(),
            Lines{"f.yaml:1:4: error: s.g: unknown value 'sinn' (did you mean 'sine'?); valid: sine, square or ramp"});
}

TEST(YamlReader, RequiredKeyMissingIsReportedAtTheSection) {
  Read r("x: 1\n");
  EXPECT_FALSE(r.reader.string("name", Need::required));
  EXPECT_EQ(r.lines(), Lines{"f.yaml:1:1: error: s: missing required key 'name'"});
}

TEST(YamlReader, PairsShapeErrors) {
  Read r("a: 3\nb: [[1, 2], [3]]\nc: [[1, 2]]\nd: [[0, 1], [1, x]]\n");
  EXPECT_FALSE(r.reader.pairs("a"));
  EXPECT_FALSE(r.reader.pairs("b"));
  EXPECT_FALSE(r.reader.pairs("c", Need::optional, 2));
  EXPECT_FALSE(r.reader.pairs("d"));
  EXPECT_EQ(r.lines(), (Lines{"f.yaml:1:4: error: s.a: expected a list of [x, y] pairs, got '3'",
                              "f.yaml:2:13: error: s.b: each point is a pair [x, y], got a list",
                              "f.yaml:3:4: error: s.c: needs at least 2 points, got 1",
                              "f.yaml:4:17: error: s.d: expected a number, got 'x'"}));
}

TEST(YamlReader, PairsRead) {
  Read r("a: [[0, 1.5], [10, -2]]\n");
  auto p = r.reader.pairs("a", Need::optional, 2);
  ASSERT_TRUE(p);
  EXPECT_EQ(*p, (std::vector<std::pair<double, double>>{{0, 1.5}, {10, -2}}));
}

TEST(YamlReader, UnknownKeySuggestsTheClosestAndListsTheKnown) {
  Read r("period: 1\nphse: 0.5\n");
  r.reader.number("period");
  r.reader.number("phase");
  r.reader.finish();
  EXPECT_EQ(r.lines(),
            Lines{"f.yaml:2:1: error: s: unknown key 'phse' (did you mean 'phase'?); valid keys: period or phase"});
}

TEST(YamlReader, UnknownKeyFarFromAnyHasNoSuggestion) {
  Read r("zzzzzz: 1\n");
  r.reader.number("period");
  r.reader.finish();
  EXPECT_EQ(r.lines(), Lines{"f.yaml:1:1: error: s: unknown key 'zzzzzz'; valid keys: period"});
}

TEST(YamlReader, AllowedKeysAreNotUnknown) {
  Read r("driver: sim\nrate: 3\n");
  r.reader.allow({"driver", "rate"});
  r.reader.finish();
  EXPECT_TRUE(r.diags.empty());
}

TEST(YamlReader, DuplicateKeyIsAnError) {
  Read r("to: a\nfrom: b\nto: c\n");
  EXPECT_EQ(r.lines(), Lines{"f.yaml:3:1: error: s: duplicate key 'to' (first at line 1); a key appears once in a mapping"});
}

TEST(YamlReader, NotAMapping) {
  Read r("- 1\n- 2\n");
  EXPECT_FALSE(r.reader.valid());
  EXPECT_EQ(r.lines(), Lines{"f.yaml:1:1: error: s: expected a mapping of key: value, got a list"});
}

TEST(YamlReader, AbsentSubsectionIsAnEmptyValidMapping) {
  Read r("a: 1\n");
  r.reader.number("a");
  auto sub = r.reader.map("block");
  EXPECT_TRUE(sub.valid());
  EXPECT_FALSE(sub.has("line"));
  sub.finish();
  EXPECT_TRUE(r.diags.empty());
}

TEST(YamlReader, TopLevelPathNamesKeysBare) {
  Read r("panel: x\npanle: y\n", "");
  EXPECT_EQ(r.reader.key_path("inputs"), "inputs");
  r.reader.string("panel");
  r.reader.finish();
  EXPECT_EQ(r.lines(),
            Lines{"f.yaml:2:1: error: panel file: unknown key 'panle' (did you mean 'panel'?); valid keys: panel"});
}

TEST(YamlReader, ClosestIsBoundedByEditDistance) {
  const std::vector<std::string> keys{"calibrate", "deadzone", "smooth"};
  EXPECT_EQ(closest("calibrat", keys), "calibrate");
  EXPECT_EQ(closest("deadzon", keys), "deadzone");
  EXPECT_EQ(closest("xyzzy", keys), "");
  EXPECT_EQ(did_you_mean("smoth", keys), " (did you mean 'smooth'?)");
  EXPECT_EQ(did_you_mean("q", keys), "");
}

}  // namespace
}  // namespace pb::config
