// demo, monitor, devices and --help as a user runs them (the real binary, stdout not a tty).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "support/child_process.hpp"

namespace pb::test {
namespace {

const std::string kDemo = std::string(PB_SOURCE_DIR) + "/config/examples/demo.yaml";

TEST(Commands, DemoRunsForItsDurationPrintsLinesAndParks) {
  ChildProcess p({panelbridge_binary(), "demo", "--duration", "2.5"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto out = p.out();
  // Not a terminal: one plain line a second, then the final table.
  EXPECT_NE(out.find("t=0.0 | rpm (line 1)"), std::string::npos) << out;
  EXPECT_NE(out.find("t=1.0 | rpm (line 1)"), std::string::npos) << out;
  EXPECT_NE(out.find("OUTPUTS"), std::string::npos) << out;
  // The final table: the RPM servo rests at its park value, 1000 us.
  const auto row = out.find("\n  rpm.rotation about [0, 0, -1] -> gauges/ser~");
  ASSERT_NE(row, std::string::npos) << out;
  const auto line = out.substr(row + 1, out.find('\n', row + 1) - row - 1);
  EXPECT_EQ(line.substr(line.size() - 15), "1000.00  parked") << line;
  EXPECT_NE(out.find("demo finished: outputs parked."), std::string::npos) << out;
}

TEST(Commands, MonitorShowsADevicesRawAndCalibratedValues) {
  ChildProcess p({panelbridge_binary(), "monitor", "--config", kDemo, "quadrant", "--duration", "1.2"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto out = p.out();
  EXPECT_NE(out.find("DEVICE quadrant"), std::string::npos) << out;
  EXPECT_NE(out.find("  quadrant/axis.Z"), std::string::npos) << out;
  EXPECT_EQ(out.find("engine/rpm"), std::string::npos) << "only the named device";
}

// Issue 13, point 6: a channel never read showed 0 in `monitor`. It shows `-` until its first
// value (here a replayed channel whose first line is far in the future), the rest its value.
TEST(Commands, MonitorShowsADashForAChannelNeverRead) {
  const auto dir = std::filesystem::temp_directory_path() / ("pb-monitor-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "late.jsonl") << "{\"t\":1000,\"channel\":\"late\",\"value\":5}\n";
  std::ofstream(dir / "p.yaml") << "panel: mon\n"
                                   "devices:\n"
                                   "  box: { driver: sim, channels: { now: { generate: constant, value: 7 } }, replay: late.jsonl }\n"
                                   "inputs:\n"
                                   "  - { from: box/now, to: sim/now }\n"
                                   "  - { from: box/late, to: sim/late }\n";
  ChildProcess p({panelbridge_binary(), "monitor", "--config", (dir / "p.yaml").string(), "box", "--duration", "1.2"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto out = p.out();
  std::filesystem::remove_all(dir);
  auto line_of = [&](const std::string& label) {
    const auto at = out.rfind("  " + label);
    return at == std::string::npos ? std::string() : out.substr(at, out.find('\n', at) - at);
  };
  const auto late = line_of("box/late");
  ASSERT_FALSE(late.empty()) << out;
  EXPECT_TRUE(late.ends_with(" -            -")) << late;  // raw and calibrated: not 0.0000
  EXPECT_EQ(late.find("0.0000"), std::string::npos) << late;
  EXPECT_NE(line_of("box/now").find("7.0000"), std::string::npos) << out;
}

TEST(Commands, MonitorSimListsDatarefs) {
  ChildProcess p({panelbridge_binary(), "monitor", "--config", kDemo, "--sim", "--duration", "1.2"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  EXPECT_NE(p.out().find("sim/cockpit2/engine/indicators/engine_speed_rpm[0]"), std::string::npos) << p.out();
}

TEST(Commands, MonitorWithoutWhatToShowSaysSo) {
  ChildProcess p({panelbridge_binary(), "monitor", "--config", kDemo});
  EXPECT_EQ(p.wait(), 1);
  EXPECT_EQ(p.err(), "panelbridge monitor: name a DEVICE of the panel, or --sim\n");
}

TEST(Commands, DevicesListsTheDriverFamilies) {
  ChildProcess p({panelbridge_binary(), "devices"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  for (const char* family : {"  sim  ", "  hid  ", "  modbus  "})
    EXPECT_NE(p.out().find(family), std::string::npos) << p.out();
  EXPECT_NE(p.out().find("HID devices ("), std::string::npos);
}

TEST(Commands, HelpListsEverySubcommand) {
  ChildProcess p({panelbridge_binary(), "--help"});
  ASSERT_EQ(p.wait(), 0);
  for (const char* cmd : {"eval", "check", "run", "demo", "devices", "monitor", "udev-rules"})
    EXPECT_NE(p.out().find(std::string("  ") + cmd + " "), std::string::npos) << cmd;
}

}  // namespace
}  // namespace pb::test
