// `panelbridge run` as a process: a replay file in, the recorded outputs out, signals.
// Expected values are computed here from the panel's numbers, not by the engine.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/child_process.hpp"
#include "support/recording_check.hpp"
#include "support/skip_or_fail.hpp"
#include "support/wait_until.hpp"
#include "support/test_dir.hpp"

namespace pb::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct Rec {
  double t;
  std::string channel;
  double value;
};

std::vector<Rec> read_records(const fs::path& p, const std::string& channel) {
  std::vector<Rec> out;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line);
    if (!j.contains("device")) continue;  // the runtime's own lines (outputs, freshness, stop)
    EXPECT_EQ(j["device"], "gauges");
    if (j["channel"] == channel) out.push_back({j["t"].get<double>(), j["channel"], j["value"].get<double>()});
  }
  return out;
}

// The values of `channel` written so far, read while the daemon runs (a line it is still writing
// is not read yet).
std::vector<double> values_so_far(const fs::path& p, const std::string& channel) {
  std::vector<double> out;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("device") || j["channel"] != channel || !j.contains("value")) continue;
    out.push_back(j["value"].get<double>());
  }
  return out;
}

// Waits (generously: a bound on a hang, not a timing check) until the last value written to
// `channel` is `value`.
bool wait_for_value(const fs::path& p, const std::string& channel, double value) {
  return wait_until([&] {
    const auto v = values_so_far(p, channel);
    return !v.empty() && std::abs(v.back() - value) < 1e-6;
  });
}

bool wait_for_log(const ChildProcess& p, const std::string& text) {
  return wait_until([&] { return p.err().find(text) != std::string::npos; });
}

// When the stop began ({"stop":...}, the runtime's line), or a very late time if none.
double stop_time(const fs::path& p) {
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line);
    if (j.contains("stop")) return j["t"].get<double>();
  }
  return 1e9;
}

// Every recording of these tests must keep the output guarantee (tests/support/recording_check).
void expect_guarantee(const fs::path& p) {
  EXPECT_EQ(recording::describe(recording::check_recording_file(p.string())), "") << p;
}

struct Workdir : TestDir {
  Workdir() : TestDir("pb-e2e") {}
};

// The gauge: rpm 0..3500 is 0..270 degrees (extrapolated past the ends, R3), the table maps
// 0..270 degrees to lo..hi us and holds its end values outside, the limits clamp last.
double golden_us(double rpm, double lim_lo = 900, double lim_hi = 2100, double lo = 1000, double hi = 2000) {
  const double deg = std::clamp(rpm / 3500.0 * 270.0, 0.0, 270.0);
  return std::clamp(lo + deg / 270.0 * (hi - lo), lim_lo, lim_hi);
}

std::string panel(const std::string& engine, const std::string& output_extra, double hi_us = 2000,
                  const std::string& limits = "[900, 2100]") {
  return "panel: e2e\n"
         "devices:\n"
         "  engine: " + engine + "\n"
         "  gauges: { driver: sim, outputs: [servo.0] }\n"
         "inputs:\n"
         "  - { from: engine/rpm, to: \"sim/cockpit2/engine/indicators/engine_speed_rpm[0]\" }\n"
         "animations:\n"
         "  rpm:\n"
         "    anim: |\n"
         "      ANIM_begin\n"
         "        ANIM_rotate 0 0 -1 0 270 0 3500 sim/cockpit2/engine/indicators/engine_speed_rpm[0]\n"
         "      ANIM_end\n"
         "outputs:\n"
         "  - { from: rpm.rotation, to: gauges/servo.0, calibrate: [[0, 1000], [270, " + std::to_string(hi_us) +
         "]], limits: " + limits + ", park: 0" + output_extra + " }\n";
}

TEST(RunE2E, ReplayedInputsGiveTheGoldenOutputSequenceThenPark) {
  Workdir w;
  w.write("rpm.jsonl",
          "{\"t\":0.3,\"channel\":\"rpm\",\"value\":0}\n"
          "{\"t\":0.6,\"channel\":\"rpm\",\"value\":1000}\n"
          "{\"t\":0.9,\"channel\":\"rpm\",\"value\":4000}\n"   // past the table: its end, 2000, then the limit 1900
          "{\"t\":1.2,\"channel\":\"rpm\",\"value\":3000}\n"
          "{\"t\":1.5,\"channel\":\"rpm\",\"value\":2000}\n");
  auto cfg = w.write("p.yaml", panel("{ driver: sim, channels: { rpm: { generate: none } }, replay: rpm.jsonl }", "",
                                     2000, "[1100, 1900]"));
  ChildProcess p({panelbridge_binary(), "run", "--config", cfg.string(), "--duration", "2.2", "--record",
                  (w.dir / "out.jsonl").string()});
  ASSERT_EQ(p.wait(), 0) << p.err();
  auto recs = read_records(w.dir / "out.jsonl", "servo.0");
  auto g = [](double rpm) { return golden_us(rpm, 1100, 1900); };
  std::vector<double> expected = {g(0), g(1000), g(4000), g(3000), g(2000), g(0) /* park */};
  ASSERT_EQ(recs.size(), expected.size()) << p.err();
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(recs[i].value, expected[i], 1e-6) << i;
  expect_guarantee(w.dir / "out.jsonl");
  EXPECT_NEAR(recs[0].value, 1100.0, 1e-9);  // the hard limits held at both ends
  EXPECT_NEAR(recs[2].value, 1900.0, 1e-9);
  for (std::size_t i = 1; i + 1 < recs.size(); ++i)  // written when its replay line came
    EXPECT_NEAR(recs[i].t, 0.3 + 0.3 * static_cast<double>(i), 0.25) << i;
}

TEST(RunE2E, SigtermParksEveryOutputAndExitsZero) {
  Workdir w;
  auto cfg = w.write("p.yaml", panel("{ driver: sim, channels: { rpm: { generate: constant, value: 1750 } } }", ""));
  ChildProcess p(run_recording(cfg.string(), (w.dir / "out.jsonl").string()));
  // The value is measured and written (the loop runs, SIGTERM is handled): then the stop.
  ASSERT_TRUE(wait_for_value(w.dir / "out.jsonl", "servo.0", golden_us(1750))) << p.err();
  p.signal(SIGTERM);
  ASSERT_EQ(p.wait(), 0) << p.err();
  auto recs = read_records(w.dir / "out.jsonl", "servo.0");
  ASSERT_GE(recs.size(), 2u) << p.err();
  EXPECT_NEAR(recs.front().value, golden_us(1750), 1e-6);
  EXPECT_NEAR(recs.back().value, golden_us(0), 1e-6);  // park recorded last
  EXPECT_NE(p.err().find("stopping: SIGTERM"), std::string::npos) << p.err();
  expect_guarantee(w.dir / "out.jsonl");
}

// Disk full for --record (/dev/full: every write fails with ENOSPC): said once, naming the file
// and the reason, and the panel runs on and stops as usual.
TEST(RunE2E, ARecordFileThatCannotBeWrittenIsSaidOnceAndTheRunGoesOn) {
  if (!std::filesystem::exists("/dev/full")) PB_SKIP_OR_FAIL("no /dev/full here");
  Workdir w;
  auto cfg = w.write("p.yaml", panel("{ driver: sim, channels: { rpm: { generate: sine, period: 1, min: 0, max: 3000 } } }", ""));
  ChildProcess p({panelbridge_binary(), "run", "--config", cfg.string(), "--duration", "2.5", "--record", "/dev/full"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const std::string err = p.err();
  const std::string said = "cannot write the record file /dev/full: No space left on device; recording stopped";
  const auto first = err.find(said);
  ASSERT_NE(first, std::string::npos) << err;
  EXPECT_EQ(err.find(said, first + 1), std::string::npos) << "said once\n" << err;
  EXPECT_NE(err.find("stopping: --duration elapsed"), std::string::npos) << err;
}

// A --record file that cannot be opened at all: not started (exit 1), naming the file, the
// reason and what to give instead; no device is opened.
TEST(RunE2E, ARecordFileThatCannotBeOpenedIsSaidAndNothingStarts) {
  Workdir w;
  auto cfg = w.write("p.yaml", panel("{ driver: sim, channels: { rpm: { generate: sine, period: 1, min: 0, max: 3000 } } }", ""));
  const std::string record = (w.dir / "no-such-folder" / "out.jsonl").string();
  ChildProcess p({panelbridge_binary(), "run", "--config", cfg.string(), "--duration", "2", "--record", record});
  ASSERT_EQ(p.wait(), 1) << p.err();
  EXPECT_NE(p.err().find("cannot open the record file " + record +
                         ": No such file or directory; give --record a file in a folder that exists"),
            std::string::npos)
      << p.err();
  EXPECT_EQ(p.err().find("device "), std::string::npos) << "nothing opened\n" << p.err();
}

TEST(RunE2E, ReloadWithNewCalibrationSlewsInsteadOfJumping) {
  Workdir w;
  const std::string engine = "{ driver: sim, channels: { rpm: { generate: constant, value: 1750 } } }";
  auto cfg = w.write("p.yaml", panel(engine, ", slew: 100"));
  ChildProcess p(run_recording(cfg.string(), (w.dir / "out.jsonl").string()));
  // 135 degrees at 100 deg/s: settled at 1500 us.
  ASSERT_TRUE(wait_for_value(w.dir / "out.jsonl", "servo.0", 1500.0)) << p.err();
  w.write("p.yaml", panel(engine, ", slew: 100", 1500));  // same angle is now 1250 us
  p.signal(SIGHUP);
  ASSERT_TRUE(wait_for_log(p, "reloaded")) << p.err();
  ASSERT_TRUE(wait_for_value(w.dir / "out.jsonl", "servo.0", 1250.0)) << p.err();  // settled again
  p.signal(SIGTERM);
  ASSERT_EQ(p.wait(), 0) << p.err();
  auto recs = read_records(w.dir / "out.jsonl", "servo.0");
  ASSERT_GE(recs.size(), 4u);
  // What the panel settled on before the stop (the stop then slews to park, checked below).
  const double stopped = stop_time(w.dir / "out.jsonl");
  while (!recs.empty() && recs.back().t >= stopped) recs.pop_back();
  bool saw_1500 = false;
  for (std::size_t i = 1; i < recs.size(); ++i) {
    const double dt = recs[i].t - recs[i - 1].t;
    // The fastest the device may move: 100 deg/s through the steeper (old) table, 3.70 us/deg.
    EXPECT_LE(std::abs(recs[i].value - recs[i - 1].value), 1000.0 / 270.0 * 100.0 * (dt + 0.01) + 1e-6)
        << "jump at record " << i << " t=" << recs[i].t;
    saw_1500 = saw_1500 || std::abs(recs[i].value - 1500.0) < 1e-6;
  }
  EXPECT_TRUE(saw_1500);
  EXPECT_NEAR(recs.back().value, 1250.0, 1e-6) << "settled on the new calibration";
  EXPECT_NE(p.err().find("reloaded"), std::string::npos) << p.err();
  expect_guarantee(w.dir / "out.jsonl");
}

TEST(RunE2E, InvalidReloadKeepsTheRunningPanelAndNamesTheError) {
  Workdir w;
  auto cfg = w.write("p.yaml", panel("{ driver: sim, channels: { rpm: { generate: constant, value: 1750 } } }", ""));
  ChildProcess p(run_recording(cfg.string(), (w.dir / "out.jsonl").string()));
  ASSERT_TRUE(wait_for_value(w.dir / "out.jsonl", "servo.0", golden_us(1750))) << p.err();  // running
  w.write("p.yaml", "panel: e2e\ndevices:\n  engine: { driver: sim, rate_hz: fast }\n");
  p.signal(SIGHUP);
  ASSERT_TRUE(wait_for_log(p, "keeping the running panel")) << p.err();
  p.signal(SIGTERM);
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto err = p.err();
  // Off a terminal: the panel's prefix, then the diagnostic with its own level word (once).
  EXPECT_NE(err.find("\n[e2e] " + cfg.string() + ":3:35: error: devices.engine.rate_hz: expected a number, got 'fast'\n"),
            std::string::npos) << err;
  EXPECT_EQ(err.find("error: " + cfg.string() + ":3:"), std::string::npos) << err;
  EXPECT_NE(err.find("keeping the running panel"), std::string::npos) << err;
  auto recs = read_records(w.dir / "out.jsonl", "servo.0");
  ASSERT_EQ(recs.size(), 2u);  // 1500 while running, park at the stop: the old panel ran on
  EXPECT_NEAR(recs[0].value, golden_us(1750), 1e-6);
  expect_guarantee(w.dir / "out.jsonl");
}

TEST(RunE2E, InvalidPanelAtStartExitsTwoWithFileLineColumn) {
  Workdir w;
  auto cfg = w.write("p.yaml", "panel: e2e\ndevices: {}\noutputs:\n  - { from: nope.rotation, to: x/y }\n");
  ChildProcess p({panelbridge_binary(), "run", "--config", cfg.string()});
  EXPECT_EQ(p.wait(), 2);
  // Refused before the file names its panel: the prefix is the instance name the unit gives it
  // (the file's name), and the diagnostic's level word is not doubled.
  EXPECT_EQ(p.err().rfind("[p] " + cfg.string() + ":4:", 0), 0u) << p.err();
  EXPECT_EQ(p.err().find("error: " + cfg.string() + ":4:"), std::string::npos) << p.err();
}

}  // namespace
}  // namespace pb::test
