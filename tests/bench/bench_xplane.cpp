// X-Plane link under load: a fake sim sends N subscribed datarefs at R Hz (one packet of at most
// 183 pairs per frame chunk, as X-Plane) to an XPlaneLink in the same process, each on its own
// thread. Measures the link thread's CPU (CLOCK_THREAD_CPUTIME_ID of that thread) and the latency
// from the fake's send_to() to the listener call, per packet, for its first and its last pair.
// That latency includes the kernel's loopback and the link thread's wake-up, so it is an upper
// bound of arrival-to-listener.
//
//   build/bin/bench_xplane [--datarefs 2000] [--rate 60] [--seconds 10] [--fifo 1]
// --fifo 1 runs the link thread SCHED_FIFO (as a unit with CPUSchedulingPolicy=fifo would), which
// separates the link's own latency from waiting in a busy machine's run queue.
// Target (issue 5): 2,000 datarefs at 60 Hz with <= 5 % of one core, p99 <= 200 us.
#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include "links/xplane/udp/xplane_link.hpp"
#include "fake_xplane.hpp"
#include "thread_cpu.hpp"
#include "xplane_load.hpp"

namespace {

using namespace pb::xplane;
using Clock = std::chrono::steady_clock;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// Runs on the link's thread only.
struct LatencyListener : LinkListener {
  explicit LatencyListener(const testing::FakeXPlane& s) : sim(s) {
    first.reserve(1 << 20);
    last.reserve(1 << 20);
  }
  void on_value(std::size_t, std::string_view, double v) override {
    // Plain load/store: only this thread writes; main reads a roughly current count.
    values.store(values.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    const auto seq = static_cast<std::int64_t>(v);
    if (seq == current) return;
    current = seq;
    const std::int64_t sent = sim.send_time(static_cast<std::uint64_t>(seq));
    if (measuring.load(std::memory_order_relaxed) && sent > 0) first.push_back(now_ns() - sent);
  }
  // Every pair of a bench packet carries the packet's number, so the last pair's latency is taken
  // when the link says the datagram is done.
  void on_values_done() override {
    const std::int64_t sent = sim.send_time(static_cast<std::uint64_t>(current));
    if (measuring.load(std::memory_order_relaxed) && sent > 0) last.push_back(now_ns() - sent);
  }
  void on_link_state(bool l, std::string_view why) override {
    live.store(l);
    std::fprintf(stderr, "link: %s (%.*s)\n", l ? "live" : "not live", static_cast<int>(why.size()), why.data());
  }

  const testing::FakeXPlane& sim;
  std::atomic<bool> measuring{false};
  std::atomic<bool> live{false};
  std::atomic<std::uint64_t> values{0};
  std::int64_t current = -1;
  std::vector<std::int64_t> first, last;
};

double percentile_us(std::vector<std::int64_t> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  return static_cast<double>(v[i]) / 1000.0;
}

}  // namespace

int main(int argc, char** argv) {
  pb::bench::XPlaneLoad load;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!pb::bench::read_load_option(load, argv[i], argv[i + 1])) {
      std::fprintf(stderr, "usage: %s [--datarefs N] [--rate HZ] [--seconds S] [--fifo 0|1]\n", argv[0]);
      return 2;
    }
  }
  auto [datarefs, rate, seconds, fifo] = load;

  testing::FakeOptions fo;
  fo.frame_hz = rate;
  fo.sequence_values = true;
  fo.fifo_priority = fifo ? 10 : 0;
  testing::FakeXPlane sim(fo);
  LatencyListener listener(sim);

  boost::asio::io_context io;
  XPlaneConfig cfg;
  cfg.host = "127.0.0.1";
  cfg.port = sim.port();
  cfg.rate_hz = rate;
  cfg.stale_after = 5;
  XPlaneLink link(io, cfg, listener);
  std::vector<Subscription> wanted;
  for (int i = 0; i < datarefs; ++i) wanted.push_back({"sim/bench/value[" + std::to_string(i) + "]", rate});
  link.set_subscriptions(wanted);
  if (auto why = link.start()) {
    std::fprintf(stderr, "%s\n", why->c_str());
    return 1;
  }
  auto work = boost::asio::make_work_guard(io);
  std::thread loop([&] { io.run(); });
  if (fifo) {
    sched_param sp{};
    sp.sched_priority = 10;
    if (int e = pthread_setschedparam(loop.native_handle(), SCHED_FIFO, &sp)) {
      std::fprintf(stderr, "SCHED_FIFO refused: %s\n", std::strerror(e));
      fifo = false;
    }
  }

  // Warm-up: every batch of subscriptions sent (100 per 100 ms) and a second of steady data.
  const auto warm_end = Clock::now() + std::chrono::seconds(30);
  while (sim.subscriptions().size() < static_cast<std::size_t>(datarefs) && Clock::now() < warm_end)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (sim.subscriptions().size() < static_cast<std::size_t>(datarefs)) {
    std::fprintf(stderr, "only %zu of %d subscriptions reached the fake sim\n", sim.subscriptions().size(), datarefs);
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));

  const std::uint64_t packets0 = sim.data_packets_sent();
  const std::uint64_t values0 = listener.values.load();
  const double cpu0 = thread_cpu_seconds(loop.native_handle());
  const auto t0 = Clock::now();
  listener.measuring = true;
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  listener.measuring = false;
  const double cpu1 = thread_cpu_seconds(loop.native_handle());
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const std::uint64_t packets = sim.data_packets_sent() - packets0;
  const std::uint64_t values = listener.values.load() - values0;

  std::promise<LinkCounters> counters;
  boost::asio::post(io, [&] {
    counters.set_value(link.counters());
    link.stop();
    work.reset();
  });
  const LinkCounters c = counters.get_future().get();
  loop.join();

  const double cpu_pct = 100.0 * (cpu1 - cpu0) / wall;
  const std::uint64_t dropped = c.dropped_foreign + c.dropped_wrong_header + c.dropped_truncated +
                                c.dropped_oversized + c.dropped_malformed + c.dropped_unknown_index;
  std::printf("bench_xplane: %d datarefs at %.0f Hz, %.1f s measured, link thread %s\n", datarefs, rate, wall,
              fifo ? "SCHED_FIFO" : "SCHED_OTHER");
  std::printf("| metric                         | value      | target   |\n");
  std::printf("|--------------------------------|------------|----------|\n");
  std::printf("| packets/s (sent by fake)       | %10.0f |          |\n", static_cast<double>(packets) / wall);
  std::printf("| values/s (to listener)         | %10.0f |          |\n", static_cast<double>(values) / wall);
  std::printf("| link thread CPU, %% of a core   | %10.2f | <= 5     |\n", cpu_pct);
  std::printf("| CPU per value, ns              | %10.1f |          |\n",
              values ? 1e9 * (cpu1 - cpu0) / static_cast<double>(values) : 0.0);
  std::printf("| latency first pair p50, us     | %10.1f |          |\n", percentile_us(listener.first, 0.50));
  std::printf("| latency first pair p99, us     | %10.1f | <= 200   |\n", percentile_us(listener.first, 0.99));
  std::printf("| latency last pair p50, us      | %10.1f |          |\n", percentile_us(listener.last, 0.50));
  std::printf("| latency last pair p99, us      | %10.1f | <= 200   |\n", percentile_us(listener.last, 0.99));
  std::printf("| latency last pair max, us      | %10.1f |          |\n", percentile_us(listener.last, 1.0));
  std::printf("| packets measured               | %10zu |          |\n", listener.last.size());
  std::printf("| dropped (all classes)          | %10llu | 0        |\n", static_cast<unsigned long long>(dropped));
  return 0;
}
