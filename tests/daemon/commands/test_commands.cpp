// demo, monitor, devices, check and --help as a user runs them (the real binary, stdout not a tty).
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/child_process.hpp"
#include "support/text_count.hpp"

namespace pb::test {
namespace {

const std::string kDemo = std::string(PB_SOURCE_DIR) + "/config/examples/demo.yaml";

std::string write_panel(const std::string& text) {
  const std::string path = ChildProcess::temp_path("panel") + ".yaml";
  std::ofstream(path) << text;
  return path;
}

std::string line_starting(const std::string& out, const std::string& start) {
  const auto at = out.find("\n" + start);
  if (at == std::string::npos) return {};
  return out.substr(at + 1, out.find('\n', at + 1) - at - 1);
}

TEST(Commands, DemoRunsForItsDurationPrintsLinesAndParks) {
  ChildProcess p({panelbridge_binary(), "demo", "--duration", "2.5"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto out = p.out();
  // Not a terminal: one plain line a second (blocks by their animation names), then the table.
  EXPECT_EQ(out.rfind("t=0.", 0), 0u) << out;
  EXPECT_NE(out.find(" | rpm "), std::string::npos) << out;
  EXPECT_NE(out.find(" | throttle (0, 0, "), std::string::npos) << "a translation shows its offset\n" << out;
  EXPECT_NE(out.find("\nt=1."), std::string::npos) << out;
  EXPECT_NE(out.find("\nX-PLANE   none (the panel has no sim: section)\n"), std::string::npos) << out;
  // The final table: the RPM servo rests at its park value, 1000 us; names are never cut.
  const auto row = line_starting(out, "  rpm.rotation about [0, 0, -1] -> gauges/servo.0  ");
  ASSERT_FALSE(row.empty()) << out;
  EXPECT_EQ(row.substr(row.size() - 15), "1000.00  parked") << row;
  EXPECT_EQ(out.find('~'), std::string::npos) << out;
  EXPECT_NE(out.find("demo finished: outputs parked."), std::string::npos) << out;
}

TEST(Commands, DemoOfAnotherPanelNamesObjBlocksByFileAndLineAndLampsByTheirLevel) {
  const std::string dir = std::string(PB_SOURCE_DIR) + "/config/examples";
  ChildProcess obj({panelbridge_binary(), "demo", "--config", dir + "/six-pack.yaml", "--duration", "0.3"});
  ASSERT_EQ(obj.wait(), 0) << obj.err();
  EXPECT_NE(obj.out().find("\n  alt100 (six-pack.obj line 27)  "), std::string::npos) << obj.out();
  const std::string panel = write_panel(
      "panel: lamp\ndevices:\n"
      "  engine: { driver: sim, channels: { rpm: { generate: constant, value: 800 } } }\n"
      "  lamps: { driver: sim, outputs: [lamp.0] }\n"
      "inputs:\n  - { from: engine/rpm, to: sim/rpm }\n"
      "outputs:\n  - { from: sim/rpm, to: lamps/lamp.0, threshold: 1000, lit_when: below }\n");
  ChildProcess lamp({panelbridge_binary(), "demo", "--config", panel, "--duration", "0.5"});
  ASSERT_EQ(lamp.wait(), 0) << lamp.err();
  // The lamp's row shows the value it compares (800), the device value and lit.
  EXPECT_NE(lamp.out().find("\n  sim/rpm -> lamps/lamp.0  800.00    1.00  lit"), std::string::npos) << lamp.out();
  std::remove(panel.c_str());
}

TEST(Commands, LogLinesOffATerminalHaveNoSyslogPrefixAndNoColour) {
  ChildProcess p({panelbridge_binary(), "demo", "--duration", "0.5"}, {"TERM=xterm"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  EXPECT_NE(p.err().find("[demo] panel demo running: devices 3/3 online, 4 datarefs, X-Plane none (the panel has no "
                         "sim: section), last error: none\n"),
            std::string::npos)
      << p.err();
  EXPECT_EQ(p.err().find('<'), std::string::npos) << p.err();
  EXPECT_EQ(p.err().find('\x1b'), std::string::npos) << p.err();
}

TEST(Commands, MonitorShowsADevicesRawAndCalibratedValues) {
  ChildProcess p({panelbridge_binary(), "monitor", "--config", kDemo, "quadrant", "--duration", "1.2"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto out = p.out();
  EXPECT_NE(out.find("\nDEVICE  quadrant: online\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\n  quadrant/axis.Z  "), std::string::npos) << out;
  EXPECT_NE(out.find("  sim/cockpit2/engine/actuators/throttle_ratio[0]\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("engine/rpm"), std::string::npos) << "only the named device";
  // Only that device was opened: the others never came online.
  EXPECT_NE(p.err().find("device quadrant online"), std::string::npos) << p.err();
  EXPECT_EQ(p.err().find("device engine"), std::string::npos) << p.err();
  EXPECT_EQ(p.err().find("device gauges"), std::string::npos) << p.err();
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
  // The row's words: label, raw, calibrated, the dataref it writes.
  auto words_of = [&](const std::string& label) {
    std::vector<std::string> w;
    const auto at = out.rfind("\n  " + label + " ");
    if (at == std::string::npos) return w;
    std::istringstream line(out.substr(at + 1, out.find('\n', at + 1) - at - 1));
    for (std::string word; line >> word;) w.push_back(word);
    return w;
  };
  EXPECT_EQ(words_of("box/late"), (std::vector<std::string>{"box/late", "-", "-", "sim/late"})) << out;
  const auto now = words_of("box/now");
  ASSERT_EQ(now.size(), 4u) << out;
  EXPECT_EQ(std::stod(now[1]), 7.0);  // measured: its value
}

TEST(Commands, MonitorOfAnOutputDeviceListsWhatRunWouldWrite) {
  ChildProcess p({panelbridge_binary(), "monitor", "--config", kDemo, "gauges", "--duration", "0.3"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto out = p.out();
  EXPECT_NE(out.find("  no input of the panel reads gauges\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\nOUTPUTS (written by `run`, not by monitor: 4 outputs)\n  servo.0 <- rpm.rotation about [0, 0, -1]\n"),
            std::string::npos)
      << out;
}

// A Modbus TCP device in the same panel: `monitor quadrant` must not connect to it, `run` does
// (the control that proves the listener would see a connection).
TEST(Commands, MonitorOpensOnlyTheDeviceItShows) {
  const int srv = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
  ASSERT_GE(srv, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(srv, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(srv, 4), 0);
  socklen_t len = sizeof a;
  ::getsockname(srv, reinterpret_cast<sockaddr*>(&a), &len);
  const std::string panel = write_panel(
      "panel: two\ndevices:\n"
      "  quadrant: { driver: sim, channels: { axis.Z: { generate: constant, value: 7 } } }\n"
      "  io: { driver: modbus, tcp: { host: 127.0.0.1, port: " + std::to_string(ntohs(a.sin_port)) +
      " }, channels: [{ name: flaps, unit: 1, table: holding, address: 0 }] }\n"
      "inputs:\n  - { from: quadrant/axis.Z, to: sim/x }\n  - { from: io/flaps, to: sim/flaps }\n");
  {
    ChildProcess m({panelbridge_binary(), "monitor", "--config", panel, "quadrant", "--duration", "1"});
    ASSERT_EQ(m.wait(), 0) << m.err();
    EXPECT_NE(m.out().find("\n  quadrant/axis.Z  7.00  "), std::string::npos) << m.out();
    EXPECT_LT(::accept(srv, nullptr, nullptr), 0) << "monitor connected to the Modbus device it does not show";
  }
  ChildProcess r({panelbridge_binary(), "run", "--config", panel, "--duration", "1"});
  ASSERT_EQ(r.wait(), 0) << r.err();
  const int c = ::accept(srv, nullptr, nullptr);
  EXPECT_GE(c, 0) << "run did not connect: the control failed";
  if (c >= 0) ::close(c);
  ::close(srv);
  std::remove(panel.c_str());
}

TEST(Commands, MonitorOfAnUnknownDeviceSuggestsTheClosestAndExits2) {
  ChildProcess p({panelbridge_binary(), "monitor", "--config", kDemo, "quadrnt"});
  EXPECT_EQ(p.wait(), 2);
  EXPECT_EQ(p.err(), "panelbridge monitor: " + kDemo +
                         " has no device 'quadrnt' (did you mean 'quadrant'?); its devices: quadrant, engine, gauges\n");
  EXPECT_EQ(p.out(), "");
}

TEST(Commands, MonitorSimWithoutASimSectionListensWithHostAuto) {
  // The demo panel has no sim: section and every dataref it reads is its own but the landing
  // light toggle's, which follows the sim (a click in the 3-D cockpit): no value yet, so "-".
  ChildProcess p({panelbridge_binary(), "monitor", "--config", kDemo, "--sim", "--duration", "0.5"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  // Off a terminal: a line a second, then the whole table once at the end.
  EXPECT_EQ(p.out().rfind("t=0.0 | X-PLANE waiting for a beacon on 239.255.1.1:49707 (host: auto) | "
                          "sim/cockpit2/switches/landing_lights_on -\n", 0), 0u) << p.out();
  EXPECT_NE(p.out().find("\npanelbridge monitor --sim (the panel has no sim: section: host: auto)   t = "),
            std::string::npos) << p.out();
  EXPECT_EQ(count_of(p.out(), "SIM DATAREFS"), 1u) << p.out();
  EXPECT_NE(p.out().find("\nX-PLANE   waiting for a beacon on 239.255.1.1:49707 (host: auto)\n"), std::string::npos)
      << p.out();
  EXPECT_NE(p.out().find("\nSIM DATAREFS                               value\n"
                         "  sim/cockpit2/switches/landing_lights_on      -\n"),
            std::string::npos)
      << p.out();
  EXPECT_NE(p.err().find("[demo] X-Plane link: waiting for a beacon on 239.255.1.1:49707 (host: auto)\n"),
            std::string::npos)
      << p.err();
}

TEST(Commands, MonitorWithoutWhatToShowSaysSo) {
  ChildProcess p({panelbridge_binary(), "monitor", "--config", kDemo});
  EXPECT_EQ(p.wait(), 1);
  EXPECT_EQ(p.err(), "panelbridge monitor: name a DEVICE of the panel, or --sim, or --share\n");
}

TEST(Commands, MonitorOfADeviceAndTheSimAtOnceIsRefused) {
  ChildProcess p({panelbridge_binary(), "monitor", "--config", kDemo, "quadrant", "--sim"});
  EXPECT_EQ(p.wait(), 1);
  EXPECT_EQ(p.err(), "panelbridge monitor: name one of a DEVICE, --sim or --share (each opens only what it shows)\n");
}

TEST(Commands, CheckOpensNoDeviceSoAMissingHidrawPasses) {
  const std::string panel = write_panel(
      "panel: stick\ndevices:\n  stick: { driver: hid, match: { path: /dev/hidraw-pb-missing } }\n"
      "inputs:\n  - { from: stick/axis.X, to: sim/x }\n");
  ChildProcess p({panelbridge_binary(), "check", panel});
  EXPECT_EQ(p.wait(), 0) << p.err();
  EXPECT_EQ(p.out(), panel + ": ok (panel stick: 1 device, 1 input, 0 animations, 0 outputs)\n");
  EXPECT_EQ(p.err(), "");
  std::remove(panel.c_str());
}

TEST(Commands, CheckDevicesOpensThemAndReportsOneThatIsNotThere) {
  const std::string panel = write_panel(
      "panel: stick\ndevices:\n  stick: { driver: hid, match: { path: /dev/hidraw-pb-missing } }\n"
      "inputs:\n  - { from: stick/axis.X, to: sim/x }\n");
  ChildProcess p({panelbridge_binary(), "check", "--devices", panel});
  EXPECT_EQ(p.wait(), 2) << p.err();
  EXPECT_EQ(p.out(), "");
  EXPECT_EQ(p.err().rfind(panel + ":3:3: error: device stick (hid) is not there: no device matches path "
                          "/dev/hidraw-pb-missing (--devices)\n", 0),
            0u)
      << p.err();
  EXPECT_NE(p.err().find(panel + ": invalid (1 error)\n"), std::string::npos) << p.err();
  std::remove(panel.c_str());
}

TEST(Commands, CheckDevicesFindsEveryNamedChannelOnDevicesThatAreThere) {
  ChildProcess p({panelbridge_binary(), "check", "--devices", kDemo});
  EXPECT_EQ(p.wait(), 0) << p.err();
  EXPECT_EQ(p.out(),
            "  device quadrant (sim): online, 2 channels named, all there\n"
            "  device engine (sim): online, 2 channels named, all there\n"
            "  device gauges (sim): online, 4 channels named, all there\n" +
                kDemo + ": ok (panel demo: 3 devices, 4 inputs, 4 animations, 4 outputs, devices opened)\n");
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
  EXPECT_NE(p.out().find("MobiFlight boards"), std::string::npos) << p.out();
}

TEST(Commands, AMisspeltCommandIsNamedWithTheNearestOne) {
  ChildProcess p({panelbridge_binary(), "chek", "f.yaml"});
  EXPECT_EQ(p.wait(), 1);
  EXPECT_EQ(p.err(),
            "panelbridge: unknown command 'chek' (did you mean 'check'?); the commands are: eval, check, run, demo, "
            "devices, monitor, schema, udev-rules (panelbridge --help)\n");
}

TEST(Commands, DevicesAndDemoHelpSayWhatTheyCover) {
  ChildProcess devices({panelbridge_binary(), "devices", "--help"});
  ASSERT_EQ(devices.wait(), 0);
  EXPECT_NE(devices.out().find("MobiFlight boards"), std::string::npos) << devices.out();
  ChildProcess demo({panelbridge_binary(), "demo", "--help"});
  ASSERT_EQ(demo.wait(), 0);
  EXPECT_NE(demo.out().find("your own panel"), std::string::npos) << demo.out();
}

}  // namespace
}  // namespace pb::test
