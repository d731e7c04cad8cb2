// The whole X-Plane path under load (issue 5): a fake sim sends N subscribed datarefs at R Hz to
// a running panel in this process: XPlaneBridge -> PanelRuntime (bus, N animations of one
// ANIM_rotate each, N outputs) -> a `driver: sim` gauges device. The panel is generated; it is
// built and wired exactly as PanelHost does (PanelRuntime::build, start, XPlaneBridge::attach),
// on one loop thread, with the fake on its own thread.
//
// Measured:
//   - CPU of the loop thread (CLOCK_THREAD_CPUTIME_ID via pthread_getcpuclockid), per second of
//     wall time, over the measuring window: everything the daemon does for the data (receive,
//     parse, bus, evaluation, output chains, sim driver writes, the recorder if on).
//   - latency per output write: from the fake's stamp just before send_to() of packet k (every
//     value in packet k is k) to the sim driver's write of the output whose value is k (the
//     recorder's timestamp, taken in SimDriver::write). Includes the loopback, the loop thread's
//     wake-up, draining the frame's other packets, and one propagation. Every output write of
//     the window is a sample.
// Two passes: without a recorder (CPU as in a real panel, whose outputs go to hardware), then
// with an in-memory recorder (the latency stamps; its push_back cost is in that pass's CPU).
//
//   build/bin/bench_xplane_panel [--datarefs 2000] [--rate 60] [--seconds 10] [--fifo 0|1]
// Targets: <= 5 % of one core, p99 <= 200 us.
#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include "daemon/panel_runtime.hpp"
#include "daemon/xplane_bridge.hpp"
#include "drivers/sim/output_recorder.hpp"
#include <atomic>
#include "fake_xplane.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double thread_cpu_seconds(pthread_t t) {
  clockid_t id;
  if (pthread_getcpuclockid(t, &id) != 0) return 0;
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double percentile_us(std::vector<std::int64_t>& v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  return static_cast<double>(v[i]) / 1000.0;
}

// N animations, one ANIM_rotate each (the angle equals the dataref's value), N identity outputs.
std::string panel_yaml(int n, std::uint16_t port, double rate) {
  std::string y = "panel: bench\n"
                  "sim:\n"
                  "  xplane: { host: 127.0.0.1, port: " + std::to_string(port) + ", rate_hz: " +
                  std::to_string(static_cast<int>(rate)) + ", stale_after: 5 }\n"
                  "devices:\n"
                  "  gauges: { driver: sim }\n"
                  "animations:\n";
  for (int i = 0; i < n; ++i)
    y += "  a" + std::to_string(i) + ":\n    anim: |\n      ANIM_begin\n        ANIM_rotate 0 0 -1 0 1000000 0 1000000 "
         "sim/bench/value[" + std::to_string(i) + "]\n      ANIM_end\n";
  y += "outputs:\n";
  for (int i = 0; i < n; ++i)
    y += "  - { from: a" + std::to_string(i) + ".rotation, to: gauges/s." + std::to_string(i) +
         ", calibrate: [[0, 0], [1000000, 1000000]] }\n";
  return y;
}

struct Result {
  double wall = 0, cpu = 0;
  std::uint64_t packets = 0, values = 0, writes = 0, dropped = 0;
  std::vector<std::int64_t> latency_ns;
  bool ok = false;
};

Result run_once(int datarefs, double rate, double seconds, bool fifo, bool record) {
  Result res;
  pb::xplane::testing::FakeOptions fo;
  fo.frame_hz = rate;
  fo.sequence_values = true;
  fo.fifo_priority = fifo ? 10 : 0;
  pb::xplane::testing::FakeXPlane sim(fo);

  const fs::path file = fs::temp_directory_path() / ("pb-bench-panel-" + std::to_string(getpid()) + ".yaml");
  std::ofstream(file) << panel_yaml(datarefs, sim.port(), rate);
  pb::Diagnostics diags;
  auto panel = pb::config::load_panel(file.string(), diags);
  fs::remove(file);
  if (!panel) {
    std::fprintf(stderr, "%s", diags.format().c_str());
    return res;
  }
  bool invalid = false;
  auto xcfg = pb::daemon::parse_sim_section(*panel, diags, &invalid);
  boost::asio::io_context io;
  std::shared_ptr<pb::sim::OutputRecorder> recorder;
  // The latency pass: the recorder keeps nothing (no JSON line, no record); an observer stores
  // each write's stamp and value in a vector reserved up front (its cost is in that pass's CPU).
  struct Stamp {
    double t, value;
  };
  std::vector<Stamp> stamps;
  std::atomic<bool> stamping{false};
  if (record) {
    recorder = std::make_shared<pb::sim::OutputRecorder>();
    recorder->keep_in_memory(false);
    stamps.reserve(static_cast<std::size_t>(rate * datarefs * (seconds + 2)) + 1024);
    recorder->set_observer([&](double t, const std::string&, const std::string&, double v) {
      if (stamping.load(std::memory_order_relaxed) && stamps.size() < stamps.capacity()) stamps.push_back({t, v});
    });
  }
  pb::daemon::PanelRuntime::Options ro;
  ro.epoch = Clock::now();
  ro.recorder = recorder;
  ro.sim_link = true;
  auto rt = pb::daemon::PanelRuntime::build(*panel, io, ro, diags);
  if (!rt || !xcfg) {
    std::fprintf(stderr, "%s", diags.format().c_str());
    return res;
  }
  pb::daemon::XPlaneBridge bridge(io, *xcfg);
  rt->start();
  if (auto why = bridge.start()) {
    std::fprintf(stderr, "%s\n", why->c_str());
    return res;
  }
  bridge.attach(*rt);

  auto work = boost::asio::make_work_guard(io);
  std::thread loop([&] { io.run(); });
  if (fifo) {
    sched_param sp{};
    sp.sched_priority = 10;
    if (int e = pthread_setschedparam(loop.native_handle(), SCHED_FIFO, &sp))
      std::fprintf(stderr, "SCHED_FIFO refused: %s\n", std::strerror(e));
  }
  auto on_loop = [&](auto f) {
    std::promise<decltype(f())> p;
    boost::asio::post(io, [&] { p.set_value(f()); });
    return p.get_future().get();
  };
  auto writes = [&] { return rt->device("gauges")->counters().writes_out; };

  const auto warm_end = Clock::now() + std::chrono::seconds(30);
  while (sim.subscriptions().size() < static_cast<std::size_t>(datarefs) && Clock::now() < warm_end)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const bool subscribed = sim.subscriptions().size() == static_cast<std::size_t>(datarefs);
  if (!subscribed)
    std::fprintf(stderr, "only %zu of %d subscriptions reached the fake sim\n", sim.subscriptions().size(), datarefs);
  std::this_thread::sleep_for(std::chrono::seconds(1));

  const std::uint64_t packets0 = sim.data_packets_sent();
  const std::uint64_t values0 = on_loop([&] { return bridge.link().counters().values_in; });
  const std::uint64_t writes0 = on_loop(writes);
  stamping = true;
  const double cpu0 = thread_cpu_seconds(loop.native_handle());
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const double cpu1 = thread_cpu_seconds(loop.native_handle());
  res.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  res.cpu = cpu1 - cpu0;
  res.packets = sim.data_packets_sent() - packets0;
  const auto c = on_loop([&] { return bridge.link().counters(); });
  res.values = c.values_in - values0;
  res.writes = on_loop(writes) - writes0;
  on_loop([&] {
    stamping = false;
    return 0;
  });
  res.dropped = c.dropped_foreign + c.dropped_wrong_header + c.dropped_truncated + c.dropped_oversized +
                c.dropped_malformed + c.dropped_unknown_index;
  on_loop([&] {
    rt->stop();
    bridge.stop();
    work.reset();
    return 0;
  });
  loop.join();

  if (record) {
    const auto epoch_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(ro.epoch.time_since_epoch()).count();
    const auto t0_s = std::chrono::duration<double>(t0 - ro.epoch).count();
    for (const auto& r : stamps) {
      if (r.t < t0_s || r.t > t0_s + res.wall) continue;
      const auto k = std::llround(r.value);
      if (k < 0) continue;
      const std::int64_t sent = sim.send_time(static_cast<std::uint64_t>(k));
      if (sent <= 0) continue;
      res.latency_ns.push_back(epoch_ns + static_cast<std::int64_t>(r.t * 1e9) - sent);
    }
  }
  res.ok = subscribed;
  return res;
}

}  // namespace

int main(int argc, char** argv) {
  int datarefs = 2000;
  double rate = 60;
  double seconds = 10;
  bool fifo = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--datarefs")) datarefs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--rate")) rate = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--fifo")) fifo = std::atoi(argv[i + 1]) != 0;
    else {
      std::fprintf(stderr, "usage: %s [--datarefs N] [--rate HZ] [--seconds S] [--fifo 0|1]\n", argv[0]);
      return 2;
    }
  }
  Result plain = run_once(datarefs, rate, seconds, fifo, false);
  Result rec = run_once(datarefs, rate, seconds, fifo, true);
  if (!plain.ok || !rec.ok) return 1;
  auto pct = [](const Result& r) { return 100.0 * r.cpu / r.wall; };
  auto per_s = [](std::uint64_t n, const Result& r) { return static_cast<double>(n) / r.wall; };
  std::printf("bench_xplane_panel: %d datarefs -> %d animations -> %d sim outputs at %.0f Hz, %.1f s per pass, "
              "loop thread %s, %u CPUs online\n",
              datarefs, datarefs, datarefs, rate, seconds, fifo ? "SCHED_FIFO" : "SCHED_OTHER",
              std::thread::hardware_concurrency());
  std::printf("| metric                                  | no recorder | recorder   | target  |\n");
  std::printf("|-----------------------------------------|-------------|------------|---------|\n");
  std::printf("| packets/s sent by the fake              | %11.0f | %10.0f |         |\n", per_s(plain.packets, plain),
              per_s(rec.packets, rec));
  std::printf("| values/s into the bridge                | %11.0f | %10.0f |         |\n", per_s(plain.values, plain),
              per_s(rec.values, rec));
  std::printf("| output writes/s at the sim driver       | %11.0f | %10.0f |         |\n", per_s(plain.writes, plain),
              per_s(rec.writes, rec));
  std::printf("| loop thread CPU, %% of one core          | %11.2f | %10.2f | <= 5    |\n", pct(plain), pct(rec));
  std::printf("| loop CPU per value, ns                  | %11.1f | %10.1f |         |\n",
              plain.values ? 1e9 * plain.cpu / static_cast<double>(plain.values) : 0.0,
              rec.values ? 1e9 * rec.cpu / static_cast<double>(rec.values) : 0.0);
  const std::size_t n = rec.latency_ns.size();
  std::printf("| send -> output write p50, us            |             | %10.1f |         |\n",
              percentile_us(rec.latency_ns, 0.50));
  std::printf("| send -> output write p99, us            |             | %10.1f | <= 200  |\n",
              percentile_us(rec.latency_ns, 0.99));
  std::printf("| send -> output write max, us            |             | %10.1f |         |\n",
              percentile_us(rec.latency_ns, 1.0));
  std::printf("| latency samples (output writes)         |             | %10zu |         |\n", n);
  std::printf("| dropped packets/pairs (all classes)     | %11llu | %10llu | 0       |\n",
              static_cast<unsigned long long>(plain.dropped), static_cast<unsigned long long>(rec.dropped));
  return 0;
}
