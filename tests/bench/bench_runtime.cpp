// bench_runtime: a whole panel in one process on sim devices. 256 input channels, each
// feeding one dataref, one OBJ8 block and one servo output; every input changes at RATE Hz
// (default 1000). Measures, on the loop thread (the only thread):
//   - input-sample-to-output-write latency: from SimDriver::inject() of a channel to the
//     sim gauge's write() of the output that channel drives, p50/p99/max;
//   - CPU seconds per second (CLOCK_THREAD_CPUTIME_ID), injection included;
//   - idle CPU: the same panel with nothing changing.
// usage: bench_runtime [seconds=5] [rate_hz=1000] [channels=256]
#include <time.h>

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "daemon/panel_runtime.hpp"
#include "drivers/sim/sim_driver.hpp"

using namespace pb;
using Clock = std::chrono::steady_clock;

namespace {

double thread_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

std::string panel_text(int n) {
  std::string s = "panel: bench\ndevices:\n  in:\n    driver: sim\n    channels:\n";
  for (int i = 0; i < n; ++i) s += "      ch." + std::to_string(i) + ": { generate: none }\n";
  s += "  gauges: { driver: sim }\ninputs:\n";
  for (int i = 0; i < n; ++i)
    s += "  - from: in/ch." + std::to_string(i) + "\n    to: bench/value[" + std::to_string(i) +
         "]\n    calibrate: [[0, 0], [1023, 1]]\n";
  s += "animations:\n";
  for (int i = 0; i < n; ++i)
    s += "  a" + std::to_string(i) + ": { anim: \"ANIM_begin\\nANIM_rotate 0 0 1 0 270 0 1 bench/value[" +
         std::to_string(i) + "]\\nANIM_end\" }\n";
  s += "outputs:\n";
  for (int i = 0; i < n; ++i)
    s += "  - { from: a" + std::to_string(i) + ".rotation, to: gauges/servo." + std::to_string(i) +
         ", calibrate: [[0, 1000], [270, 2000]], limits: [900, 2100] }\n";
  return s;
}

double pct(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  const double rate = argc > 2 ? std::atof(argv[2]) : 1000.0;
  const int n = argc > 3 ? std::atoi(argv[3]) : 256;

  boost::asio::io_context loop;
  Diagnostics diags;
  auto panel = config::load_panel_text(panel_text(n), "bench.yaml", diags);
  if (!panel) {
    std::fputs(diags.format().c_str(), stderr);
    return 1;
  }
  auto recorder = std::make_shared<sim::OutputRecorder>();
  recorder->keep_in_memory(false);
  daemon::PanelRuntime::Options opt;
  opt.recorder = recorder;
  const auto epoch = opt.epoch;
  auto rt = daemon::PanelRuntime::build(*panel, loop, opt, diags);
  if (!rt) {
    std::fputs(diags.format().c_str(), stderr);
    return 1;
  }
  rt->start();
  auto& in = dynamic_cast<sim::SimDriver&>(*rt->device("in"));
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("ch." + std::to_string(i));

  std::vector<double> inject_t(n, 0);
  std::vector<double> latencies;
  latencies.reserve(static_cast<std::size_t>(seconds * rate * n) + 16);
  bool measuring = false;
  recorder->set_observer([&](double t, const std::string&, const std::string& ch, double) {
    if (!measuring) return;
    const int i = std::atoi(ch.c_str() + 6);  // "servo.N"
    if (i >= 0 && i < n && inject_t[i] > 0) latencies.push_back(t - inject_t[i]);
  });
  auto since_epoch = [&] { return std::chrono::duration<double>(Clock::now() - epoch).count(); };

  // Idle: nothing changes; the loop should sleep.
  double cpu0 = thread_cpu();
  loop.run_for(std::chrono::milliseconds(static_cast<int>(std::min(2.0, seconds) * 1000)));
  const double idle_cpu = (thread_cpu() - cpu0) / std::min(2.0, seconds);

  // Load: every channel gets a new value at `rate` Hz.
  boost::asio::steady_timer timer(loop);
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  auto next = Clock::now();
  long long round = 0;
  std::function<void()> tick = [&] {
    ++round;
    for (int i = 0; i < n; ++i) {
      inject_t[i] = since_epoch();
      // A triangle wave so every round changes every value.
      in.inject(names[i], static_cast<double>((round * 7 + i) % 1024));
    }
    next += period;
    timer.expires_at(next);
    timer.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) tick();
    });
  };
  measuring = true;
  loop.restart();
  cpu0 = thread_cpu();
  const auto wall0 = Clock::now();
  tick();
  loop.run_for(std::chrono::milliseconds(static_cast<int>(seconds * 1000)));
  const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  const double cpu = (thread_cpu() - cpu0) / wall;
  measuring = false;
  const double samples = static_cast<double>(round) * n;

  std::printf("bench_runtime: %d inputs -> %d outputs, every input at %.0f Hz, %.1f s\n", n, n, rate, wall);
  std::printf("| measure | value | goal |\n|---|---|---|\n");
  std::printf("| samples delivered | %.0f (%.0f /s) | |\n", samples, samples / wall);
  std::printf("| output writes | %zu | |\n", latencies.size());
  std::printf("| latency p50 | %.1f us | |\n", pct(latencies, 0.50) * 1e6);
  std::printf("| latency p99 | %.1f us | <= 100 us |\n", pct(latencies, 0.99) * 1e6);
  std::printf("| latency max | %.1f us | |\n", pct(latencies, 1.0) * 1e6);
  std::printf("| CPU, loaded | %.2f %% of one core | <= 5 %% |\n", cpu * 100);
  std::printf("| CPU, idle | %.4f %% of one core | <= 0.1 %% |\n", idle_cpu * 100);
  std::printf("| CPU per sample | %.0f ns | |\n", samples > 0 ? cpu * wall / samples * 1e9 : 0.0);
  rt->stop();
  return 0;
}
