// Runs INSIDE the test VM: the real `panelbridge run` binary drives a PCA9685 (i2c-stub at
// 0x40) from a panel (fixtures/pca9685_panel.yaml: the demo's rpm and asi gauges) whose inputs
// replay a short flight. The expected LED registers are computed here from the panel's own
// tables (rotate keys -> degrees -> calibrate -> us -> limits -> counts) for the replay's last
// sample, and after exit the park value (servo.0) and the release of an `off_when_parked`
// output (servo.1: full off).
// usage: test_vm_panel_run PANELBRIDGE_BINARY (this file and test_vm_panel_boundaries.cpp)
#include <execinfo.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <sstream>
#include <thread>

#include "config/panel_config.hpp"
#include "drivers/pca9685/pca9685_registers.hpp"
#include "tests/kernel/i2c_stub.hpp"

namespace pb {
namespace {

using namespace std::chrono_literals;
std::string g_panelbridge;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Piecewise linear through increasing x, held at the ends.
double lerp(const std::vector<std::pair<double, double>>& t, double x) {
  if (x <= t.front().first) return t.front().second;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (x <= t[i].first) {
      const auto& [x0, y0] = t[i - 1];
      const auto& [x1, y1] = t[i];
      return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
    }
  return t.back().second;
}

struct Expected {
  int last = 0;  // OFF count for the replay's last sample
  int park = 0;  // OFF count of the park value
};

// The channel's counts for the dataref value `v`, from the panel's animation and output.
Expected expected_for(const config::PanelConfig& panel, const config::OutputSpec& out, double v) {
  const auto* anim = panel.animation(out.animation);
  EXPECT_TRUE(anim && anim->model);
  std::vector<std::pair<double, double>> keys;
  for (const auto& k : anim->model->commands.at(0).keys) keys.emplace_back(k.input, k.output.x);
  auto counts = [&](double degrees) {
    double us = lerp(out.calibrate, degrees);
    if (out.limits) us = std::clamp(us, out.limits->first, out.limits->second);
    return static_cast<int>(i2c::pca9685::off_count(us, 121, 25e6).value());
  };
  return {counts(lerp(keys, v)), counts(out.park.value_or(0))};
}

TEST(Pca9685PanelRun, GaugesShowTheLastReplayedSampleThenPark) {
  ASSERT_FALSE(g_panelbridge.empty()) << "usage: test_vm_panel_run PANELBRIDGE_BINARY";
  const std::string bus = vmtest::find_i2c_stub_bus();
  ASSERT_FALSE(bus.empty()) << "no i2c-stub adapter";
  vmtest::I2cPeek peek(bus, 0x40);
  ASSERT_TRUE(peek.ok());

  // The fixture, with the stub's bus, next to its replay in this run's (writable) directory.
  const std::string fixtures = std::string(PB_SOURCE_DIR) + "/tests/kernel/fixtures/";
  std::string yaml = read_file(fixtures + "pca9685_panel.yaml");
  ASSERT_NE(yaml.find("@BUS@"), std::string::npos);
  for (auto at = yaml.find("@BUS@"); at != std::string::npos; at = yaml.find("@BUS@", at)) yaml.replace(at, 5, bus);
  const auto dir = std::filesystem::current_path();
  std::ofstream(dir / "pca9685_panel.yaml") << yaml;
  std::filesystem::copy_file(fixtures + "pca9685_flight.jsonl", dir / "pca9685_flight.jsonl",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string panel_file = (dir / "pca9685_panel.yaml").string();

  Diagnostics diags;
  auto panel = config::load_panel(panel_file, diags);
  ASSERT_TRUE(panel) << diags.format();
  ASSERT_EQ(panel->outputs.size(), 2u);
  const auto rpm = expected_for(*panel, panel->outputs[0], 2450);  // the replay's last rpm
  const auto asi = expected_for(*panel, panel->outputs[1], 120);   // and airspeed
  EXPECT_EQ(rpm.last, 348);  // 2450 RPM = 189 deg = 1700 us
  EXPECT_EQ(asi.last, 346);  // 120 kt = 206.7 deg = 1688.9 us
  EXPECT_EQ(rpm.park, 205);  // 0 deg = 1000 us
  EXPECT_EQ(asi.park, 205);

  const std::string log = (dir / "panelbridge.log").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    ::dup2(::fileno(stdout), 2);
    ::execl(g_panelbridge.c_str(), g_panelbridge.c_str(), "run", "--config", panel_file.c_str(), "--duration", "9",
            static_cast<char*>(nullptr));
    std::perror("exec");
    std::_Exit(127);
  }
  // While it runs: the needles reach the last sample's values and stay there.
  const auto end = std::chrono::steady_clock::now() + 9s;
  bool reached = false;
  while (std::chrono::steady_clock::now() < end) {
    if (peek.pca9685_off(0) == rpm.last && peek.pca9685_off(1) == asi.last) {
      std::this_thread::sleep_for(500ms);  // the test's subject: and they stay there
      reached = peek.pca9685_off(0) == rpm.last && peek.pca9685_off(1) == asi.last;
      if (reached) break;
    }
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(reached) << "servo.0 " << peek.pca9685_off(0) << " (want " << rpm.last << "), servo.1 "
                       << peek.pca9685_off(1) << " (want " << asi.last << ")\n"
                       << read_file(log);
  EXPECT_EQ(peek.byte(0xFE).value_or(0), 121);
  EXPECT_EQ(peek.byte(0x01).value_or(0), 0x04);

  int status = 0;
  const auto give_up = std::chrono::steady_clock::now() + 30s;
  pid_t done = 0;
  while ((done = ::waitpid(pid, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(50ms);
  if (done == 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    FAIL() << "panelbridge did not exit after --duration\n" << read_file(log);
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status << "\n" << read_file(log);
  std::cout << "panelbridge output:\n" << read_file(log);
  // After exit: the tachometer pulses its park value (on_stop: hold); the airspeed output has
  // off_when_parked: the daemon released it after parking, so it is full off.
  EXPECT_EQ(peek.pca9685_off(0), rpm.park);
  ASSERT_TRUE(panel->outputs[1].off_when_parked);
  EXPECT_EQ(peek.pca9685_off(1), -1) << "servo.1 not released (LED1_OFF_H bit 4)";
}

}  // namespace
}  // namespace pb

namespace {
// The guest's console is a pipe: a crash would lose what gtest had buffered, and say nothing of
// where. Line-buffered output, and a backtrace on SIGSEGV/SIGABRT (execinfo: async-signal-safe
// enough for a test that is dying anyway).
void print_backtrace(int sig) {
  void* frames[64];
  const int n = ::backtrace(frames, 64);
  const char head[] = "\n*** test_vm_panel_run: fatal signal, backtrace:\n";
  [[maybe_unused]] auto w = ::write(2, head, sizeof head - 1);
  ::backtrace_symbols_fd(frames, n, 2);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}
}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::signal(SIGSEGV, print_backtrace);
  std::signal(SIGABRT, print_backtrace);
  ::testing::InitGoogleTest(&argc, argv);
  if (argc > 1) pb::g_panelbridge = argv[1];
  return RUN_ALL_TESTS();
}
