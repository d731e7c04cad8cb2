// YAML syntax errors, explained: each common slip gets a message naming it, at the place of
// the slip (not where the library noticed), and a hint saying what to write. The library's
// own messages for these are in the comments ("end of map not found" ...).
#include <gtest/gtest.h>

#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::Lines;

TEST(YamlSyntax, TabInTheIndentation) {
  // yaml-cpp: "3:3: illegal map value".
  EXPECT_EQ(test::load_lines("panel: x\ndevices:\n\tq: { driver: sim }\n"),
            Lines{"p.yaml:3:1: error: YAML syntax: a tab in the indentation; YAML indents with spaces only: replace "
                  "the tab with spaces"});
  // After spaces: "4:10: illegal map value".
  EXPECT_EQ(test::load_lines("panel: x\ndevices:\n  q:\n  \tdriver: sim\n"),
            Lines{"p.yaml:4:3: error: YAML syntax: a tab in the indentation; YAML indents with spaces only: replace "
                  "the tab with spaces"});
  // "illegal tab when looking for indentation".
  EXPECT_EQ(test::load_lines("panel: x\ninputs:\n  - from: a\n\t  to: b\n"),
            Lines{"p.yaml:4:1: error: YAML syntax: a tab in the indentation; YAML indents with spaces only: replace "
                  "the tab with spaces"});
}

TEST(YamlSyntax, UnquotedIndexInsideBraces) {
  // yaml-cpp: "2:27: end of map flow not found".
  EXPECT_EQ(test::load_lines("panel: x\ninputs:\n  - { from: q/a, to: sim/x[0] }\n"),
            Lines{"p.yaml:3:22: error: YAML syntax: 'sim/x[0]' inside { } or [ ]: its '[' starts a list there; quote "
                  "it: to: \"sim/x[0]\" (or write the entry in block style, one key per line)"});
  EXPECT_EQ(test::load_lines("panel: x\noutputs:\n  - { from: sim/cockpit2/electrical/bus_volts[0], to: g/lamp }\n"),
            Lines{"p.yaml:3:13: error: YAML syntax: 'sim/cockpit2/electrical/bus_volts[0]' inside { } or [ ]: its '[' "
                  "starts a list there; quote it: from: \"sim/cockpit2/electrical/bus_volts[0]\" (or write the entry "
                  "in block style, one key per line)"});
}

TEST(YamlSyntax, InconsistentIndentation) {
  // Less than its siblings: "4:4: end of map not found".
  EXPECT_EQ(test::load_lines("devices:\n  q:\n    driver: sim\n   rate_hz: 5\n"),
            Lines{"p.yaml:4:4: error: YAML syntax: inconsistent indentation: 3 spaces here; indent it 4 spaces, like "
                  "'driver:' on line 3"});
  // More than a key that has its value: "4:14: illegal map value".
  EXPECT_EQ(test::load_lines("devices:\n  q:\n    driver: sim\n      rate_hz: 5\n"),
            Lines{"p.yaml:4:7: error: YAML syntax: inconsistent indentation: 6 spaces here; indent it 4 spaces, like "
                  "'driver:' on line 3 (line 3 has its value already, so nothing can stand under it)"});
  // A list item's second key under its dash, not under its first key: "3:3: end of map not found".
  EXPECT_EQ(test::load_lines("inputs:\n  - from: a\n  to: b\n"),
            Lines{"p.yaml:3:3: error: YAML syntax: inconsistent indentation: 2 spaces here; indent it 4 spaces, like "
                  "'from:' on line 2"});
}

TEST(YamlSyntax, MissingColon) {
  // yaml-cpp: "3:4: illegal map value" (at the next line).
  EXPECT_EQ(test::load_lines("panel: x\ndevices\n  q: 1\n"),
            Lines{"p.yaml:2:8: error: YAML syntax: missing ':' after 'devices'; a key ends with ':': devices:"});
  // "5:12: illegal map value".
  EXPECT_EQ(test::load_lines("panel: x\ndevices:\n  q:\n    driver sim\n    rate_hz: 5\n"),
            Lines{"p.yaml:4:11: error: YAML syntax: missing ':' after 'driver'; a key is followed by ':' and a "
                  "space: driver: sim"});
}

TEST(YamlSyntax, ColonInsideAPlainValue) {
  // yaml-cpp: "1:9: illegal map value".
  EXPECT_EQ(test::load_lines("panel: x: y\n"),
            Lines{"p.yaml:1:8: error: YAML syntax: ': ' inside a plain value; quote the value: panel: \"x: y\""});
}

TEST(YamlSyntax, UnclosedQuote) {
  // yaml-cpp: "4:1: end of map flow not found" (the end of the file).
  EXPECT_EQ(test::load_lines("panel: x\ndevices:\n  q: { driver: 'sim }\n"),
            Lines{"p.yaml:3:16: error: YAML syntax: this ' is never closed; end the text with ' (a quoted text may not "
                  "run to the end of the file)"});
  // yaml-cpp loads this one without complaint (the text runs to the end); it is refused too.
  EXPECT_EQ(test::load_lines("panel: \"abc\ndevices: {}\n"),
            Lines{"p.yaml:1:8: error: YAML syntax: this \" is never closed; end the text with \" (a quoted text may "
                  "not run to the end of the file)"});
}

TEST(YamlSyntax, UnclosedOrMismatchedBracket) {
  // yaml-cpp: "3:1: end of map flow not found".
  EXPECT_EQ(test::load_lines("panel: x\ndevices: { q: { driver: sim }\ninputs: []\n"),
            Lines{"p.yaml:2:10: error: YAML syntax: this '{' is never closed; add the matching '}'"});
  // "3:1: end of sequence flow not found".
  EXPECT_EQ(test::load_lines("panel: x\nx: [[0, 1], [2, 3]\n"),
            Lines{"p.yaml:2:4: error: YAML syntax: this '[' is never closed; add the matching ']'"});
  EXPECT_EQ(test::load_lines("panel: x\nx: [[0, 1}, [2, 3]]\n"),
            Lines{"p.yaml:2:10: error: YAML syntax: '}' closes the '[' of line 2; close it with ']'"});
}

TEST(YamlSyntax, TextThatLooksOddButIsValidLoads) {
  // Brackets and quotes where YAML takes them as text: a block-style index, an apostrophe, a
  // '#' inside a snippet, a block scalar with brackets.
  bool ok = false;
  test::load_lines(std::string(test::kDevices) +
                       "inputs:\n"
                       "  - from: quadrant/axis.Z\n"
                       "    to: sim/x[0]   # it's fine here\n"
                       "animations:\n"
                       "  a:\n"
                       "    anim: |\n"
                       "      ANIM_begin  # the needle's block {\n"
                       "        ANIM_rotate 0 0 1 0 90 0 1 sim/x[0]\n"
                       "      ANIM_end\n",
                   &ok);
  EXPECT_TRUE(ok);
}

TEST(YamlSyntax, AnUnknownCauseKeepsTheLibrarysMessage) {
  EXPECT_EQ(test::load_lines("panel: x\ndevices: *nothing\n"),
            Lines{"p.yaml:2:10: error: YAML syntax: the referenced anchor is not defined"});
}

}  // namespace
}  // namespace pb::config
