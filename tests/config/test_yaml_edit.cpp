// YamlEditor: the in-place edit keeps every byte outside the edited values (comments, order,
// layout), on hand-written files in block and flow style and on every example panel and valid
// fixture; the result parses to the old document with exactly the edited values changed.
#include "config/yaml_edit.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace pb::config {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

YamlEditor editor(const std::string& text) {
  std::string err;
  auto e = YamlEditor::parse(text, &err);
  EXPECT_TRUE(e) << err;
  return *e;
}

std::string edited(const std::string& text, const YamlPath& path, const std::string& value) {
  auto e = editor(text);
  auto err = e.set(path, value);
  EXPECT_FALSE(err) << *err;
  return e.result();
}

bool same(const YAML::Node& a, const YAML::Node& b) {
  if (a.Type() != b.Type()) return false;
  if (a.IsScalar()) return a.Scalar() == b.Scalar();
  if (a.IsSequence()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same(a[i], b[i])) return false;
    return true;
  }
  if (a.IsMap()) {
    if (a.size() != b.size()) return false;
    auto ia = a.begin();
    auto ib = b.begin();
    for (; ia != a.end(); ++ia, ++ib)
      if (!same(ia->first, ib->first) || !same(ia->second, ib->second)) return false;
    return true;
  }
  return true;
}

// Every byte of `before` outside the edits is in `after`, in order, and each replaced range
// of the original was exactly one value (it parses to the node that was there).
void expect_only_edits_changed(const YamlEditor& e, const std::string& after) {
  const auto& before = e.original();
  auto edits = e.edits();
  std::stable_sort(edits.begin(), edits.end(), [](auto& a, auto& b) { return a.pos < b.pos; });
  std::size_t at_before = 0, at_after = 0;
  for (const auto& ed : edits) {
    const auto keep = ed.pos - at_before;
    ASSERT_EQ(after.substr(at_after, keep), before.substr(at_before, keep));
    at_after += keep;
    ASSERT_EQ(after.substr(at_after, ed.text.size()), ed.text);
    at_after += ed.text.size();
    at_before = ed.pos + ed.len;
  }
  EXPECT_EQ(after.substr(at_after), before.substr(at_before));
}

TEST(YamlEdit, ReplacesABlockValueAndKeepsCommentsAndLayout) {
  const std::string text =
      "# my panel\n"
      "panel: p   # the instance\n"
      "outputs:\n"
      "  - from: rpm.rotation      # tach\n"
      "    to: gauges/servo.0\n"
      "    calibrate: [[0, 1000], [270, 2000]]   # guessed\n"
      "    slew: 360\n";
  EXPECT_EQ(edited(text, {"outputs", std::size_t{0}, "calibrate"}, "[[0, 1010], [90, 1330], [270, 1990]]"),
            "# my panel\n"
            "panel: p   # the instance\n"
            "outputs:\n"
            "  - from: rpm.rotation      # tach\n"
            "    to: gauges/servo.0\n"
            "    calibrate: [[0, 1010], [90, 1330], [270, 1990]]   # guessed\n"
            "    slew: 360\n");
}

TEST(YamlEdit, ReplacesABlockSequenceValue) {
  const std::string text =
      "inputs:\n"
      "  - from: q/axis.Z\n"
      "    calibrate:\n"
      "      - [40, 0]      # lever back\n"
      "      - [1000, 1]\n"
      "    smooth: 0.05\n";
  EXPECT_EQ(edited(text, {"inputs", std::size_t{0}, "calibrate"}, "[[12, 0], [990, 1]]"),
            "inputs:\n"
            "  - from: q/axis.Z\n"
            "    calibrate:\n"
            "      [[12, 0], [990, 1]]\n"
            "    smooth: 0.05\n");
}

TEST(YamlEdit, AddsAMissingKeyToABlockMappingAfterItsLastLine) {
  const std::string text =
      "inputs:\n"
      "  - from: q/axis.Z   # lever\n"
      "    to: sim/x[0]     # throttle\n"
      "  - from: q/button.1\n"
      "    to: sim/y\n";
  EXPECT_EQ(edited(text, {"inputs", std::size_t{0}, "calibrate"}, "[[0, 0], [1023, 1]]"),
            "inputs:\n"
            "  - from: q/axis.Z   # lever\n"
            "    to: sim/x[0]     # throttle\n"
            "    calibrate: [[0, 0], [1023, 1]]\n"
            "  - from: q/button.1\n"
            "    to: sim/y\n");
}

TEST(YamlEdit, AddsAMissingKeyToAFlowMapping) {
  const std::string text = "outputs:\n  - { from: a.rotation, to: g/servo.0, park: 0 }  # one line\n";
  EXPECT_EQ(edited(text, {"outputs", std::size_t{0}, "calibrate"}, "[[0, 1000], [90, 2000]]"),
            "outputs:\n  - { from: a.rotation, to: g/servo.0, park: 0, calibrate: [[0, 1000], [90, 2000]] }  # one line\n");
  EXPECT_EQ(edited("m: {}\n", {"m", "k"}, "1"), "m: {k: 1}\n");
}

TEST(YamlEdit, ReplacesValuesInsideFlowCollectionsAndQuotedScalars) {
  const std::string text = "a: { b: \"x, y\", c: [1, 2, 3] }   # note\nd: 'it''s'\n";
  EXPECT_EQ(edited(text, {"a", "c", std::size_t{1}}, "20"), "a: { b: \"x, y\", c: [1, 20, 3] }   # note\nd: 'it''s'\n");
  EXPECT_EQ(edited(text, {"a", "b"}, "z"), "a: { b: z, c: [1, 2, 3] }   # note\nd: 'it''s'\n");
  EXPECT_EQ(edited(text, {"d"}, "\"no\""), "a: { b: \"x, y\", c: [1, 2, 3] }   # note\nd: \"no\"\n");
}

TEST(YamlEdit, FillsAnEmptyOrNullValue) {
  EXPECT_EQ(edited("a:\nb: 1\n", {"a"}, "2"), "a: 2\nb: 1\n");
  EXPECT_EQ(edited("a: ~   # none\nb: 1\n", {"a"}, "2"), "a: 2   # none\nb: 1\n");
  EXPECT_EQ(edited("a: null\n", {"a"}, "[1]"), "a: [1]\n");
}

TEST(YamlEdit, KeepsAByteOrderMarkAndAMissingFinalNewline) {
  EXPECT_EQ(edited("\xEF\xBB\xBF" "a: 1\nb: 2", {"b"}, "3"), "\xEF\xBB\xBF" "a: 1\nb: 3");
  EXPECT_EQ(edited("a:\n  b: 1", {"a", "c"}, "2"), "a:\n  b: 1\n  c: 2");
  EXPECT_EQ(edited("# µs and °\na: 1  # µs\nb: 2\n", {"b"}, "3"), "# µs and °\na: 1  # µs\nb: 3\n");
}

TEST(YamlEdit, AppendsAnEntryToABlockOrFlowListOrANewOne) {
  const std::pair<std::string, std::string> from{"from", "q/axis.Y"}, to{"to", "\"sim/x[1]\""};
  auto block = editor("inputs:\n  - from: q/axis.Z   # lever\n    to: sim/a\n\noutputs: []\n");
  ASSERT_FALSE(block.append({"inputs"}, {from, to}));
  EXPECT_EQ(block.result(),
            "inputs:\n  - from: q/axis.Z   # lever\n    to: sim/a\n  - from: q/axis.Y\n    to: \"sim/x[1]\"\n\noutputs: []\n");
  auto flow = editor("inputs: [{ from: q/axis.Z, to: sim/a }]  # flow\n");
  ASSERT_FALSE(flow.append({"inputs"}, {from, to}));
  EXPECT_EQ(flow.result(), "inputs: [{ from: q/axis.Z, to: sim/a }, { from: q/axis.Y, to: \"sim/x[1]\" }]  # flow\n");
  auto empty = editor("inputs: []\n");
  ASSERT_FALSE(empty.append({"inputs"}, {from}));
  EXPECT_EQ(empty.result(), "inputs: [{ from: q/axis.Y }]\n");
  auto none = editor("panel: p");
  ASSERT_FALSE(none.append({"inputs"}, {from, to}));
  EXPECT_EQ(none.result(), "panel: p\ninputs:\n  - from: q/axis.Y\n    to: \"sim/x[1]\"\n");
  auto null_list = editor("inputs:\npanel: p\n");
  ASSERT_FALSE(null_list.append({"inputs"}, {from}));
  EXPECT_EQ(null_list.result(), "inputs: [{ from: q/axis.Y }]\npanel: p\n");
}

TEST(YamlEdit, InsertsAnEntryBeforeAChosenItemAndItsComments) {
  const std::pair<std::string, std::string> from{"from", "q/button.3"}, to{"to", "sim/b"};
  const std::string text =
      "inputs:\n"
      "  # the lever\n"
      "  # (left)\n"
      "  - from: q/axis.Z   # lever\n"
      "    to: sim/a\n"
      "    # calibrate it later\n"
      "  - { from: q/axis.Y, to: sim/y }\n"
      "\n"
      "outputs: []\n";
  auto first = editor(text);
  ASSERT_FALSE(first.insert({"inputs"}, 0, {from, to}));
  // Above the comments that describe item 0.
  EXPECT_EQ(first.result(), "inputs:\n  - from: q/button.3\n    to: sim/b\n" + text.substr(8));
  auto second = editor(text);
  ASSERT_FALSE(second.insert({"inputs"}, 1, {from, to}));
  // A comment deeper than the dashes belongs to the item above it: it stays there.
  std::string expected = text;
  expected.insert(expected.find("  - { from: q/axis.Y"), "  - from: q/button.3\n    to: sim/b\n");
  EXPECT_EQ(second.result(), expected);
  auto last = editor(text);
  ASSERT_FALSE(last.insert({"inputs"}, 2, {from, to}));  // the size: appended
  auto appended = editor(text);
  ASSERT_FALSE(appended.append({"inputs"}, {from, to}));
  EXPECT_EQ(last.result(), appended.result());
  EXPECT_NE(editor(text).insert({"inputs"}, 3, {from}).value_or("").find("has 2 entries (insert at 0..2)"), std::string::npos);

  auto flow = editor("inputs: [{ from: q/axis.Z, to: sim/a }, { from: q/x, to: sim/x }]  # flow\n");
  ASSERT_FALSE(flow.insert({"inputs"}, 1, {from, to}));
  EXPECT_EQ(flow.result(), "inputs: [{ from: q/axis.Z, to: sim/a }, { from: q/button.3, to: sim/b }, { from: q/x, to: sim/x }]  # flow\n");
  auto unindented = editor("inputs:\n# first\n- from: q/a\n  to: sim/a\n");
  ASSERT_FALSE(unindented.insert({"inputs"}, 0, {from, to}));
  EXPECT_EQ(unindented.result(), "inputs:\n- from: q/button.3\n  to: sim/b\n# first\n- from: q/a\n  to: sim/a\n");
  auto none = editor("panel: p\n");
  ASSERT_FALSE(none.insert({"inputs"}, 0, {from}));
  EXPECT_EQ(none.result(), "panel: p\ninputs:\n  - from: q/button.3\n");
  EXPECT_NE(editor("inputs: 3\n").insert({"inputs"}, 0, {from}).value_or("").find("not a list"), std::string::npos);
}

TEST(YamlEdit, SettingOnePlaceTwiceKeepsTheLastValue) {
  auto e = editor("a: 1\nb: { c: 2 }\n");
  ASSERT_FALSE(e.set({"a"}, "5"));
  ASSERT_FALSE(e.set({"a"}, "6"));
  ASSERT_FALSE(e.set({"b", "d"}, "7"));
  ASSERT_FALSE(e.set({"b", "d"}, "8"));
  EXPECT_EQ(e.result(), "a: 6\nb: { c: 2, d: 8 }\n");
}

TEST(YamlEdit, RefusesWhatItCannotDelimitWithCertainty) {
  auto e = editor("a: |\n  text\nb: &x 1\nc: *x\nd: one\n  two\n");
  EXPECT_NE(e.set({"a"}, "1").value_or("").find("block scalar"), std::string::npos);
  EXPECT_NE(e.set({"b"}, "1").value_or("").find("anchor"), std::string::npos);
  EXPECT_NE(e.set({"c"}, "1").value_or("").find("alias"), std::string::npos);
  EXPECT_NE(e.set({"d"}, "1").value_or("").find("several lines"), std::string::npos);
  EXPECT_NE(e.set({"z", "y"}, "1").value_or("").find("does not exist"), std::string::npos);
  EXPECT_TRUE(e.edits().empty());
  std::string err;
  EXPECT_FALSE(YamlEditor::parse("a: [1, 2\n", &err));
  EXPECT_NE(err.find("YAML syntax"), std::string::npos);
}

TEST(FlowText, QuotesOnlyWhatAPlainScalarWouldNotReadBack) {
  EXPECT_EQ(flow_scalar("sim/cockpit2/x"), "sim/cockpit2/x");
  EXPECT_EQ(flow_scalar("sim/x[0]"), "\"sim/x[0]\"");
  EXPECT_EQ(flow_scalar("yes"), "\"yes\"");
  EXPECT_EQ(flow_scalar("12"), "\"12\"");
  EXPECT_EQ(flow_scalar("a \"b\""), "\"a \\\"b\\\"\"");
  EXPECT_EQ(flow_pairs({{0, 1000}, {90.5, 1500.25}}), "[[0, 1000], [90.5, 1500.25]]");
  FlowValue v{std::vector<std::pair<std::string, FlowValue>>{{"to", FlowValue{std::string("sim/x[0]")}},
                                                            {"calibrate", FlowValue{std::vector<FlowValue>{FlowValue{1.0}}}}}};
  EXPECT_EQ(flow_text(v), "{ to: \"sim/x[0]\", calibrate: [1] }");
  for (const std::string s : {"sim/x[0]", "yes", "12", "a \"b\"", "µs: x", "#c"})
    EXPECT_EQ(YAML::Load("k: " + flow_scalar(s))["k"].Scalar(), s);
}

// Every example panel and valid fixture: each input and output gets a new calibrate (replaced
// or added), a new input is appended and another inserted first; the result parses to the same document except exactly
// those values, and no byte outside them moved.
std::vector<fs::path> panels() {
  std::vector<fs::path> out;
  for (auto dir : {fs::path(PB_SOURCE_DIR) / "config/examples", fs::path(PB_SOURCE_DIR) / "tests/config/fixtures/valid"})
    if (fs::exists(dir))
      for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

class EveryPanel : public ::testing::TestWithParam<fs::path> {};

TEST_P(EveryPanel, RoundTripChangesOnlyTheEditedValues) {
  const std::string text = slurp(GetParam());
  const YAML::Node before = YAML::Load(text);
  auto e = editor(text);
  std::size_t edits = 0;
  for (const char* section : {"inputs", "outputs"}) {
    const auto list = before[section];
    if (!list || !list.IsSequence()) continue;
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].IsMap() || !list[i]["from"]) continue;
      auto err = e.set({section, i, "calibrate"}, "[[1, 2], [3, " + std::to_string(i) + "]]");
      ASSERT_FALSE(err) << GetParam() << ": " << *err;
      ++edits;
    }
  }
  if (before["inputs"] && before["inputs"].IsSequence()) {
    ASSERT_FALSE(e.append({"inputs"}, {{"from", "added/axis.X"}, {"to", "\"sim/added[3]\""}}));
    ASSERT_FALSE(e.insert({"inputs"}, 0, {{"from", "first/button.1"}, {"to", "sim/first"}}));
  }
  const std::string after = e.result();
  expect_only_edits_changed(e, after);
  // The replaced ranges were whole values.
  for (const auto& ed : e.edits()) {
    if (!ed.len) continue;
    EXPECT_NO_THROW(YAML::Load("k: " + e.original().substr(ed.pos, ed.len))) << e.original().substr(ed.pos, ed.len);
  }

  YAML::Node expected = YAML::Load(text);
  for (const char* section : {"inputs", "outputs"}) {
    auto list = expected[section];
    if (!list || !list.IsSequence()) continue;
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (list[i].IsMap() && list[i]["from"]) list[i]["calibrate"] = YAML::Load("[[1, 2], [3, " + std::to_string(i) + "]]");
    }
  }
  if (expected["inputs"] && expected["inputs"].IsSequence()) {
    expected["inputs"].push_back(YAML::Load("{ from: added/axis.X, to: \"sim/added[3]\" }"));
    YAML::Node inputs(YAML::NodeType::Sequence);
    inputs.push_back(YAML::Load("{ from: first/button.1, to: sim/first }"));
    for (const auto& item : expected["inputs"]) inputs.push_back(item);
    expected["inputs"] = inputs;
  }
  const YAML::Node got = YAML::Load(after);
  EXPECT_TRUE(same(got, expected)) << GetParam() << " (" << edits << " edits):\n" << after;
}

INSTANTIATE_TEST_SUITE_P(Panels, EveryPanel, ::testing::ValuesIn(panels()),
                         [](const auto& info) {
                           std::string n = info.param.parent_path().filename().string() + "_" + info.param.stem().string();
                           for (auto& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace pb::config
