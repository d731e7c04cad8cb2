// `panelbridge check FILE...` run as a process: exit 0 when every file is valid, 2 when any is
// invalid; every error on stderr as FILE:LINE:COL: error: MESSAGE, then a summary per file.
#include <gtest/gtest.h>

#include "run_panelbridge.hpp"

namespace pb::config {
namespace {

using test::run_panelbridge;

const std::string kFixtures = std::string(PB_SOURCE_DIR) + "/tests/config/fixtures/";

TEST(CheckCommand, ValidFileExitsZero) {
  const std::string f = kFixtures + "valid/minimal.yaml";
  auto r = run_panelbridge({"check", f});
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(r.out, f + ": ok (panel minimal: 1 device, 0 inputs, 0 animations, 0 outputs)\n");
  EXPECT_EQ(r.err, "");
}

TEST(CheckCommand, InvalidFileExitsTwoWithEveryError) {
  const std::string f = kFixtures + "invalid/three-errors.yaml";
  auto r = run_panelbridge({"check", f});
  EXPECT_EQ(r.exit, 2);
  EXPECT_EQ(r.out, "");
  // Each with its source line and a caret under the column.
  EXPECT_EQ(r.err, f + ":3:8: error: panel: 'three errors' is not a valid panel name: use letters, digits, '-' and '_' "
                       "(it names the systemd instance)\n"
                       "    3 | panel: three errors\n"
                       "      |        ^\n" +
                       f + ":7:11: error: inputs[0].from: no device named 'bx' (did you mean 'box'?); devices: box\n"
                           "    7 |   - from: bx/x\n"
                           "      |           ^\n" +
                       f + ":12:13: error: outputs[0].limits: expected [low, high] in device units with low < high\n"
                           "   12 |     limits: [2000, 1000]\n"
                           "      |             ^\n" +
                       f + ": invalid (3 errors)\n");
}

TEST(CheckCommand, ChannelErrorsFoundWhenBuilding) {
  const std::string f = kFixtures + "invalid/unknown-sim-channel.yaml";
  auto r = run_panelbridge({"check", f});
  EXPECT_EQ(r.exit, 2);
  EXPECT_EQ(r.err, f + ":9:11: error: device box (sim) has no input channel 'axis.X'; declare it under channels: "
                       "(declared: axis.Z)\n"
                       "    9 |   - from: box/axis.X\n"
                       "      |           ^\n" +
                       f + ": invalid (1 error)\n");
}

TEST(CheckCommand, OneInvalidFileAmongSeveralExitsTwo) {
  const std::string good = kFixtures + "valid/minimal.yaml";
  const std::string bad = kFixtures + "invalid/out-of-range.yaml";
  auto r = run_panelbridge({"check", good, bad});
  EXPECT_EQ(r.exit, 2);
  EXPECT_EQ(r.out, good + ": ok (panel minimal: 1 device, 0 inputs, 0 animations, 0 outputs)\n");
  EXPECT_EQ(r.err, bad + ":8:13: error: inputs[0].smooth: 100 is out of range; valid: from 0 to 60\n"
                         "    8 |     smooth: 100\n"
                         "      |             ^\n" +
                       bad + ": invalid (1 error)\n");
}

TEST(CheckCommand, MissingFileExitsTwo) {
  auto r = run_panelbridge({"check", "/nonexistent/panel.yaml"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_EQ(r.err,
            "/nonexistent/panel.yaml: error: cannot open the panel file: No such file or directory\n"
            "/nonexistent/panel.yaml: invalid (1 error)\n");
}

// Warnings leave the exit code 0; --strict makes them errors.
TEST(CheckCommand, WarningsExitZeroAndStrictMakesThemErrors) {
  const std::string f = kFixtures + "readme/lamps.yaml";
  auto r = run_panelbridge({"check", f});
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(r.out, f + ": ok (panel lamps: 2 devices, 0 inputs, 0 animations, 2 outputs)\n");
  EXPECT_NE(r.err.find(f + ":9:11: warning: outputs[0].from: nothing feeds sim/flightmodel2/gear/deploy_ratio[0]"),
            std::string::npos)
      << r.err;
  auto strict = run_panelbridge({"check", "--strict", f});
  EXPECT_EQ(strict.exit, 2);
  EXPECT_EQ(strict.out, "");
  EXPECT_NE(strict.err.find(f + ":9:11: error: outputs[0].from: nothing feeds"), std::string::npos) << strict.err;
  EXPECT_EQ(strict.err.substr(strict.err.rfind('\n', strict.err.size() - 2) + 1), f + ": invalid (3 errors)\n");
}

// `run` refuses what `check` refuses, with exit 2: an odd file among them.
TEST(CheckCommand, RunRefusesAnOddFileWithExitTwo) {
  auto r = run_panelbridge({"run", "--config", kFixtures});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find(kFixtures + ": error: is a directory, not a panel file (name a file in it)"), std::string::npos)
      << r.err;
  auto c = run_panelbridge({"check", kFixtures});
  EXPECT_EQ(c.exit, 2);
  EXPECT_EQ(c.err, kFixtures + ": error: is a directory, not a panel file (name a file in it)\n" + kFixtures +
                       ": invalid (1 error)\n");
}

TEST(CheckCommand, NoFileIsAUsageError) {
  auto r = run_panelbridge({"check"});
  EXPECT_EQ(r.exit, 1);
  EXPECT_NE(r.err.find("FILE"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace pb::config
