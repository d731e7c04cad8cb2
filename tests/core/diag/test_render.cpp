// render(): the form `check` prints on a terminal: the one-line diagnostic, the rest of a
// multi-line message, the source line with a caret under the column, the hint.
#include <gtest/gtest.h>

#include "diag/render.hpp"

namespace pb {
namespace {

// The strings are built before the Diagnostic (its members moved in): a braced Diagnostic{..., "text"}
// built them in place, and g++ 12 at -O3 took the clean-up path of a throwing std::string
// constructor for a use of the already built where.file (-Wmaybe-uninitialized).
Diagnostic diag_at(Severity severity, int line, int column, std::string message, std::string hint = {}) {
  return {severity, {"p.yaml", line, column}, std::move(message), std::move(hint)};
}
Diagnostic error_at(int line, int column, std::string message, std::string hint = {}) {
  return diag_at(Severity::error, line, column, std::move(message), std::move(hint));
}

const char* kText =
    "panel: demo\n"                                   // 1
    "devices:\n"                                      // 2
    "  q: { driver: sim, rate_hz: 5000000 }\n"        // 3
    "\tx: 1\n"                                        // 4
    "  name: \"K\xC3\xA4se\", rate: 3\n";             // 5  (UTF-8: one column for the umlaut)

TEST(DiagRender, LineCaretUnderTheColumn) {
  EXPECT_EQ(render(error_at(3, 31, "devices.q.rate_hz: 5000000 is out of range; valid: from 0.1 to 10000"), kText),
            "p.yaml:3:31: error: devices.q.rate_hz: 5000000 is out of range; valid: from 0.1 to 10000\n"
            "    3 |   q: { driver: sim, rate_hz: 5000000 }\n"
            "      |                               ^\n");
}

TEST(DiagRender, HintOnItsOwnLineAndInTheOneLineForm) {
  const auto d = error_at(4, 1, "YAML syntax: a tab in the indentation", "replace the tab with spaces");
  EXPECT_EQ(d.format(), "p.yaml:4:1: error: YAML syntax: a tab in the indentation; replace the tab with spaces");
  // The tab is shown as the spaces it stands for; the caret stands at its start.
  EXPECT_EQ(render(d, kText),
            "p.yaml:4:1: error: YAML syntax: a tab in the indentation\n"
            "    4 |         x: 1\n"
            "      | ^\n"
            "hint: replace the tab with spaces\n");
}

TEST(DiagRender, ColumnAfterATabAndAfterUtf8) {
  EXPECT_EQ(render(error_at(4, 2, "m"), kText), "p.yaml:4:2: error: m\n    4 |         x: 1\n      |         ^\n");
  // "K\xC3\xA4se" is 5 bytes, 4 columns: the caret under ", rate" (byte column 18) moves one left.
  EXPECT_EQ(render(error_at(5, 18, "m"), kText),
            "p.yaml:5:18: error: m\n    5 |   name: \"K\xC3\xA4se\", rate: 3\n      |                 ^\n");
}

TEST(DiagRender, MultiLineMessageKeepsItsLinesBeforeTheSource) {
  const auto d = error_at(3, 3,
                          "outputs[0].from: block at line 41 moves about 2 axes; write 'adi.rotation about [x, y, z]':\n"
                          "  rotation about [0, 0, 1]: -90 to 90 degrees (line 42)\n"
                          "  rotation about [1, 0, 0]: -30 to 30 degrees (line 46)");
  EXPECT_EQ(render(d, kText),
            "p.yaml:3:3: error: outputs[0].from: block at line 41 moves about 2 axes; write 'adi.rotation about [x, y, "
            "z]':\n"
            "  rotation about [0, 0, 1]: -90 to 90 degrees (line 42)\n"
            "  rotation about [1, 0, 0]: -30 to 30 degrees (line 46)\n"
            "    3 |   q: { driver: sim, rate_hz: 5000000 }\n"
            "      |   ^\n");
}

TEST(DiagRender, WarningsAndUnknownPlaces) {
  const Diagnostic w = diag_at(Severity::warning, 1, 1, "nothing writes it", "add an input");
  EXPECT_EQ(render(w, kText), "p.yaml:1:1: warning: nothing writes it\n    1 | panel: demo\n      | ^\nhint: add an input\n");
  // No line (a file-level error), a line past the end, no text: the header and the hint only.
  EXPECT_EQ(render(error_at(0, 0, "is a directory"), kText), "p.yaml: error: is a directory\n");
  EXPECT_EQ(render(error_at(9, 1, "m"), kText), "p.yaml:9:1: error: m\n");
  EXPECT_EQ(render(error_at(2, 1, "m", "h"), ""), "p.yaml:2:1: error: m\nhint: h\n");
  // A line without a column: the line, no caret.
  EXPECT_EQ(render(error_at(2, 0, "m"), kText), "p.yaml:2: error: m\n    2 | devices:\n");
}

TEST(DiagRender, CrLfAndLastLineWithoutNewline) {
  EXPECT_EQ(render(error_at(2, 3, "m"), "a: 1\r\nbb: 2"), "p.yaml:2:3: error: m\n    2 | bb: 2\n      |   ^\n");
}

TEST(DiagRender, ALongLineIsCutAroundTheColumn) {
  const std::string line = std::string(300, 'a') + "X" + std::string(300, 'b');
  const std::string out = render(error_at(1, 301, "m"), line + "\n");
  const auto shown = out.substr(out.find("| ") + 2, out.find('\n', out.find("| ")) - out.find("| ") - 2);
  EXPECT_EQ(shown.size(), 160u);
  EXPECT_EQ(shown.substr(0, 3), "...");
  EXPECT_EQ(shown.substr(157), "...");
  const auto caret_line = out.substr(out.rfind("| ") + 2);
  EXPECT_EQ(shown[caret_line.find('^')], 'X') << out;
}

}  // namespace
}  // namespace pb
