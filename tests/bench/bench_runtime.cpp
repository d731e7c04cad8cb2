// bench_runtime: a whole panel in one process on sim devices, on the loop thread (the only
// thread). Three loads, each in the same run:
//   full    N inputs (default 256), each feeding one dataref, one OBJ8 block and one servo
//           output, every input changing at RATE Hz (default 1000), delivered as one batch per
//           round (as one HID report or CAN burst carries many channels): CPU per sample, and
//           the latency from a sample's arrival (the batch's injection) to its output's write
//           (the sim gauge's write), p50/p99/max;
//   sparse  32 inputs at 100 Hz each, every sample its own wake-up (phases spread over the
//           period): CPU per wake-up, the cost of the loop around the work;
//   idle    nothing changes: the loop should sleep.
// Beside them, two baselines of what a wake-up costs this machine with no daemon work: the
// same timer loop with no sample, and the loop woken through a pipe by another thread at the
// same rate (a real device's hidraw node, CAN socket or tty wakes the loop that way).
// CPU is CLOCK_THREAD_CPUTIME_ID, the injection included.
// usage: bench_runtime [seconds=5] [rate_hz=1000] [channels=256]
//        bench_runtime --count [rounds=2000] [channels=256]   (for callgrind: no timers, no
//        sleeping; `rounds` full batches, then rounds*8 single-sample wake-ups, each a poll of
//        the loop; instruction counts per sample are then exact and repeatable:
//        valgrind --tool=callgrind --toggle-collect='*inject*' build/bin/bench_runtime --count)
#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "daemon/runtime/panel_runtime.hpp"
#include "drivers/sim/sim_driver.hpp"
#include "support/needle_panel.hpp"

using namespace pb;
using Clock = std::chrono::steady_clock;

namespace {

double thread_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

std::string panel_text(int n) {
  namespace needles = pb::test::needles;
  return "panel: bench\ndevices:\n  in:\n    driver: sim\n    channels:\n" + needles::silent_channels(n) +
         "  gauges: { driver: sim }\ninputs:\n" + needles::inputs(n, "bench/value") + "animations:\n" +
         needles::animations(n, 1, "bench/value") + "outputs:\n" + needles::servo_outputs(n, ", limits: [900, 2100]");
}

double pct(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

struct Panel {
  boost::asio::io_context loop;
  std::shared_ptr<sim::OutputRecorder> recorder = std::make_shared<sim::OutputRecorder>();
  std::unique_ptr<daemon::PanelRuntime> rt;
  sim::SimDriver* in = nullptr;
  std::vector<drivers::ChannelId> ids;
  Clock::time_point epoch;

  bool build(int n) {
    Diagnostics diags;
    auto panel = config::load_panel_text(panel_text(n), "bench.yaml", diags);
    if (!panel) {
      std::fputs(diags.format().c_str(), stderr);
      return false;
    }
    recorder->keep_in_memory(false);
    daemon::PanelRuntime::Options opt;
    opt.recorder = recorder;
    epoch = opt.epoch;
    rt = daemon::PanelRuntime::build(*panel, loop, opt, diags);
    if (!rt) {
      std::fputs(diags.format().c_str(), stderr);
      return false;
    }
    rt->start();
    in = &dynamic_cast<sim::SimDriver&>(*rt->device("in"));
    for (int i = 0; i < n; ++i) ids.push_back(*in->input_channel("ch." + std::to_string(i)));
    return true;
  }
  double since_epoch() const { return std::chrono::duration<double>(Clock::now() - epoch).count(); }
};

// Runs `tick` every `period` on p's loop for `seconds`; returns {wall, cpu} seconds.
std::pair<double, double> drive(Panel& p, double period, double seconds, const std::function<void()>& tick) {
  boost::asio::steady_timer timer(p.loop);
  const auto step = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
  auto next = Clock::now();
  std::function<void()> arm = [&] {
    tick();
    next += step;
    timer.expires_at(next);
    timer.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) arm();
    });
  };
  p.loop.restart();
  const double cpu0 = thread_cpu();
  const auto wall0 = Clock::now();
  arm();
  p.loop.run_for(std::chrono::milliseconds(static_cast<int>(seconds * 1000)));
  const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  return {wall, thread_cpu() - cpu0};
}

// The loop woken through a file descriptor instead of a timer, as a real device wakes it (a
// hidraw node, a CAN socket, a serial port): another thread writes one byte into a pipe every
// `period`; the loop waits for it readable, reads it, waits again. No sample, no timer on the
// loop. Returns {wakes, loop thread cpu seconds}.
std::pair<long long, double> drive_fd(boost::asio::io_context& loop, double period, double seconds) {
  int fds[2];
  if (::pipe2(fds, O_NONBLOCK | O_CLOEXEC) != 0) return {0, 0};
  boost::asio::posix::stream_descriptor rd(loop, fds[0]);
  long long wakes = 0;
  std::function<void()> wait = [&] {
    rd.async_wait(boost::asio::posix::descriptor_base::wait_read, [&](const boost::system::error_code& ec) {
      if (ec) return;
      char buf[64];
      while (::read(fds[0], buf, sizeof buf) > 0) {
      }
      ++wakes;
      wait();
    });
  };
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    const long step = static_cast<long>(period * 1e9);
    while (!stop.load(std::memory_order_relaxed)) {
      next.tv_nsec += step;
      while (next.tv_nsec >= 1'000'000'000) {
        next.tv_nsec -= 1'000'000'000;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      const char b = 1;
      (void)!::write(fds[1], &b, 1);
    }
  });
  loop.restart();
  const double cpu0 = thread_cpu();
  wait();
  loop.run_for(std::chrono::milliseconds(static_cast<int>(seconds * 1000)));
  const double cpu = thread_cpu() - cpu0;
  stop = true;
  writer.join();
  rd.close();
  ::close(fds[1]);
  loop.restart();
  loop.poll();  // the cancelled wait
  return {wakes, cpu};
}

}  // namespace

// The same two loads without timers, for instruction counts.
int count_mode(int rounds, int n) {
  Panel full;
  if (!full.build(n)) return 1;
  std::vector<sim::SimDriver::Injection> batch(static_cast<std::size_t>(n));
  for (int r = 0; r < rounds; ++r) {
    for (int i = 0; i < n; ++i)
      batch[static_cast<std::size_t>(i)] = {full.ids[static_cast<std::size_t>(i)], static_cast<double>((r * 7 + i) % 1024)};
    full.in->inject(batch);
    full.loop.restart();
    full.loop.poll();
  }
  Panel sparse;
  if (!sparse.build(32)) return 1;
  for (long long w = 0; w < rounds * 8LL; ++w) {
    const auto i = static_cast<std::size_t>(w % 32);
    const sim::SimDriver::Injection one{sparse.ids[i], static_cast<double>((w / 32 * 7 + static_cast<long long>(i)) % 1024)};
    sparse.in->inject(std::span<const sim::SimDriver::Injection>(&one, 1));
    sparse.loop.restart();
    sparse.loop.poll();
  }
  std::printf("count mode: %d batches of %d samples, %d single-sample wake-ups\n", rounds, n, rounds * 8);
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--count")
    return count_mode(argc > 2 ? std::atoi(argv[2]) : 2000, argc > 3 ? std::atoi(argv[3]) : 256);
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  const double rate = argc > 2 ? std::atof(argv[2]) : 1000.0;
  const int n = argc > 3 ? std::atoi(argv[3]) : 256;

  // full: every input at `rate`, one batch per round.
  Panel full;
  if (!full.build(n)) return 1;
  std::vector<double> latencies;
  latencies.reserve(static_cast<std::size_t>(seconds * rate * n) + 16);
  double batch_t = 0;
  bool measuring = false;
  full.recorder->set_observer([&](double t, const std::string&, const std::string&, double) {
    if (measuring) latencies.push_back(t - batch_t);
  });
  // Idle first: nothing changes; the loop should sleep.
  const auto idle = drive(full, 3600, std::min(2.0, seconds), [] {});
  std::vector<sim::SimDriver::Injection> batch(static_cast<std::size_t>(n));
  long long round = 0;
  measuring = true;
  const auto [wall, cpu] = drive(full, 1.0 / rate, seconds, [&] {
    ++round;
    // A triangle wave so every round changes every value.
    for (int i = 0; i < n; ++i) batch[static_cast<std::size_t>(i)] = {full.ids[static_cast<std::size_t>(i)],
                                                                       static_cast<double>((round * 7 + i) % 1024)};
    batch_t = full.since_epoch();
    full.in->inject(batch);
  });
  measuring = false;
  const double samples = static_cast<double>(round) * n;

  // sparse: 32 inputs at 100 Hz, one sample per wake-up.
  Panel sparse;
  if (!sparse.build(32)) return 1;
  long long wakes = 0;
  const auto [swall, scpu] = drive(sparse, 1.0 / (32 * 100.0), seconds, [&] {
    const auto i = static_cast<std::size_t>(wakes % 32);
    const sim::SimDriver::Injection one{sparse.ids[i], static_cast<double>((wakes / 32 * 7 + static_cast<long long>(i)) % 1024)};
    ++wakes;
    sparse.in->inject(std::span<const sim::SimDriver::Injection>(&one, 1));
  });

  // The baseline of the same run: the same timer at the same rate on the same loop, no
  // sample (the panel idles): what one wake-up of the loop costs this machine by itself
  // (timerfd_settime and epoll_wait; in a VM, far more than the daemon's work).
  long long bare_wakes = 0;
  const auto [bwall, bcpu] = drive(sparse, 1.0 / (32 * 100.0), seconds, [&] { ++bare_wakes; });
  (void)bwall;
  // The same rate of wake-ups through a descriptor, as real devices wake the loop.
  const auto [fd_wakes, fd_cpu] = drive_fd(sparse.loop, 1.0 / (32 * 100.0), seconds);
  const double per_fd = fd_wakes > 0 ? fd_cpu / static_cast<double>(fd_wakes) * 1e9 : 0.0;
  const double per_wake = wakes > 0 ? scpu / static_cast<double>(wakes) * 1e9 : 0.0;
  const double per_bare = bare_wakes > 0 ? bcpu / static_cast<double>(bare_wakes) * 1e9 : 0.0;

  std::printf("bench_runtime: %d inputs -> %d outputs at %.0f Hz (batched per round), %.1f s; "
              "32 inputs at 100 Hz (one sample per wake-up)\n", n, n, rate, wall);
  std::printf("| measure | value | goal |\n|---|---|---|\n");
  std::printf("| samples delivered | %.0f (%.0f /s) | |\n", samples, samples / wall);
  std::printf("| CPU per sample, %d x %.0f Hz | %.0f ns | <= 150 ns |\n", n, rate, samples > 0 ? cpu / samples * 1e9 : 0.0);
  std::printf("| CPU, loaded | %.2f %% of one core | <= 4 %% |\n", cpu / wall * 100);
  // The loop's own wake-up (the baseline row below) is paid once per round, shared by its n samples.
  std::printf("| CPU per sample, the loop's wake-up taken out (baseline below / %d) | %.0f ns | |\n", n,
              samples > 0 ? (cpu - per_bare * 1e-9 * static_cast<double>(round)) / samples * 1e9 : 0.0);
  std::printf("| latency p50 (arrival -> output written) | %.1f us | |\n", pct(latencies, 0.50) * 1e6);
  std::printf("| latency p99 | %.1f us | <= 50 us |\n", pct(latencies, 0.99) * 1e6);
  std::printf("| latency max | %.1f us | |\n", pct(latencies, 1.0) * 1e6);
  std::printf("| CPU per wake-up, 32 x 100 Hz | %.0f ns (%lld wake-ups) | |\n", per_wake, wakes);
  std::printf("| baseline: the same timer loop, no sample | %.0f ns (%lld wake-ups) | |\n", per_bare, bare_wakes);
  std::printf("| the daemon's share of a wake-up (the two above) | %.0f ns | <= 1000 ns |\n", per_wake - per_bare);
  std::printf("| baseline: the loop woken through a pipe (as a device fd wakes it), no timer, no sample | %.0f ns (%lld wake-ups) | |\n",
              per_fd, fd_wakes);
  std::printf("| CPU, idle | %.4f %% of one core | ~0 |\n", idle.second / idle.first * 100);
  (void)swall;
  full.rt->stop();
  sparse.rt->stop();
  return 0;
}
