// The panel file's YAML nesting and alias-expansion limits (config/yaml_limits.hpp), through
// the loader: each refused at FILE:LINE:COL with the limit and what to change.
#include "config/yaml_limits.hpp"

#include <gtest/gtest.h>

#include <string>

#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::Lines;
using test::load_lines;

// `depth` nested flow sequences: [[[...]]].
std::string nested(int depth) {
  return "panel: t\ndevices: {}\nx: " + std::string(static_cast<std::size_t>(depth), '[') +
         std::string(static_cast<std::size_t>(depth), ']') + "\n";
}

// The billion laughs: each anchor holds ten aliases of the one before; `levels` anchors.
std::string laughs(int levels) {
  std::string s = "panel: t\ndevices: {}\nl0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int i = 1; i < levels; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    s += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) s += (k ? ", " : "") + prev;
    s += "]\n";
  }
  return s;
}

TEST(YamlLimits, NestingPastTheLimitIsRefusedAtTheCollectionThatGoesTooDeep) {
  // The top mapping is level 1, so the sequences reach levels 2..depth+1; level 33 starts at
  // column 4 + 31 = 35 of line 3.
  EXPECT_EQ(load_lines(nested(kMaxYamlDepth)),
            Lines{"p.yaml:3:35: error: this sequence is nested 33 levels deep, past the limit of 32 for a panel file; "
                  "a real panel nests about 6 levels: flatten it (is it the right file?)"});
}

TEST(YamlLimits, NestingAtTheLimitPassesTheCheck) {
  Diagnostics d;
  EXPECT_TRUE(check_yaml_limits(nested(kMaxYamlDepth - 1), "p.yaml", d)) << d.items().front().format();
  EXPECT_TRUE(d.empty());
}

TEST(YamlLimits, BillionLaughsIsRefusedAtTheAliasThatExpandsPastTheLimit) {
  // Nine levels would be 10^9 nodes. l3 (line 6) expands to 11111 nodes, 12.4 thousand counted
  // by its end; l4 (line 7) repeats it ten times: its 8th alias (column 10 + 7 * 5) passes 100000.
  const auto lines = load_lines(laughs(9));
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0],
            "p.yaml:7:45: error: the alias *l3 brings the panel file past the limit of 100000 YAML nodes with its "
            "aliases expanded (an alias repeats all that its anchor holds, so nested aliases multiply); write the "
            "repeated part out once, or nest fewer aliases");
}

TEST(YamlLimits, AFewAliasesWithinTheLimitAreFine) {
  Diagnostics d;
  EXPECT_TRUE(check_yaml_limits(laughs(4), "p.yaml", d));  // 11110 nodes expanded
  EXPECT_TRUE(d.empty());
  // The same file against a smaller limit: counted with the expansion, not by its text.
  EXPECT_FALSE(check_yaml_limits(laughs(4), "p.yaml", d, {.max_depth = kMaxYamlDepth, .max_nodes = 5000}));
  ASSERT_EQ(d.items().size(), 1u);
  EXPECT_EQ(d.items()[0].where.line, 6);  // l3's aliases of l2 (100 nodes each) pass 5000
}

TEST(YamlLimits, ManyPlainNodesArePastTheLimitTooWithoutAliases) {
  Diagnostics d;
  EXPECT_FALSE(check_yaml_limits("a: [1, 2, 3, 4, 5, 6, 7, 8]\n", "p.yaml", d, {.max_depth = 32, .max_nodes = 6}));
  ASSERT_EQ(d.items().size(), 1u);
  EXPECT_EQ(d.items()[0].format(),
            "p.yaml:1:14: error: the panel file has more than 6 YAML nodes, the limit for a panel file; a real panel "
            "has a few thousand: split it, one file per panel (is it the right file?)");
}

TEST(YamlLimits, ASyntaxErrorIsLeftToTheLoaderWhichPlacesIt) {
  Diagnostics d;
  EXPECT_TRUE(check_yaml_limits("a: [1, 2\n", "p.yaml", d));
  EXPECT_TRUE(d.empty());
  bool ok = true;
  EXPECT_FALSE(load_lines("a: [1, 2\n", &ok).empty());
  EXPECT_FALSE(ok);
}

}  // namespace
}  // namespace pb::config
