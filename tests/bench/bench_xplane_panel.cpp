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
//     wake-up, the packets of the frame ahead of packet k, and packet k's own propagation.
//     Every output write of the window is a sample; those of a frame's first packet (nothing
//     ahead of it) are also reported alone.
//   - the loop thread's involuntary context switches in the window (was it preempted?), and the
//     steal time of the VM's CPUs (did the host take them?).
// Three passes: without a recorder (CPU as in a real panel, whose outputs go to hardware), then
// with an in-memory recorder (the latency stamps; its push_back cost is in that pass's CPU),
// then the baseline: the same fake and traffic to a bare blocking socket that only stamps each
// packet's arrival, the machine's floor for loopback and a thread's wake-up.
//
//   build/bin/bench_xplane_panel [--datarefs 2000] [--rate 60] [--seconds 10] [--fifo 0|1]
//                                [--changing-every M]
//   build/bin/bench_xplane_panel --count FRAMES [DATAREFS]   (instruction counts: see count_mode)
// --changing-every M: only every M-th dataref changes (the others stay 0), as in a real sim's
// frame, where most datarefs hold still; the default 1 changes all of them every frame.
// Targets: <= 5 % of one core, p99 <= 200 us.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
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
#include <memory>
#include <optional>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include "daemon/runtime/panel_runtime.hpp"
#include "daemon/host/xplane_bridge.hpp"
#include "drivers/sim/output_recorder.hpp"
#include "links/xplane/udp/xplane_wire.hpp"
#include "fake_xplane.hpp"
#include "thread_cpu.hpp"
#include "loop_thread.hpp"
#include "xplane_load.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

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
  std::vector<std::int64_t> latency_ns;        // every output write
  std::vector<std::int64_t> first_packet_ns;   // writes of a frame's first packet only
  std::uint64_t preempted = 0;                 // the loop thread's involuntary context switches
  double steal_s = 0;                          // CPU time the hypervisor took from this VM's CPUs
  bool ok = false;
};

// A packet starts a frame when it was sent more than a millisecond after the one before it (the
// fake sends a frame's packets back to back, frames 16.7 ms apart at 60 Hz).
bool starts_frame(const pb::xplane::testing::FakeXPlane& sim, std::uint64_t k) {
  return k == 0 || sim.send_time(k) - sim.send_time(k - 1) > 1'000'000;
}

// nonvoluntary_ctxt_switches of one thread of this process (/proc/self/task/TID/status).
std::uint64_t involuntary_switches(pid_t tid) {
  std::ifstream f("/proc/self/task/" + std::to_string(tid) + "/status");
  std::string key;
  std::uint64_t n = 0;
  while (f >> key) {
    if (key == "nonvoluntary_ctxt_switches:") {
      f >> n;
      return n;
    }
    f.ignore(4096, '\n');
  }
  return 0;
}

// Steal time of all CPUs so far, in seconds (/proc/stat's first line, 8th value, in USER_HZ).
double steal_seconds() {
  std::ifstream f("/proc/stat");
  std::string cpu;
  std::uint64_t v[8] = {};
  f >> cpu;
  for (auto& x : v) f >> x;
  return static_cast<double>(v[7]) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// The machine's floor for the same traffic: the same fake at the same rate sending to a bare
// blocking UDP socket on its own thread, which does nothing but stamp each packet's arrival
// (send -> recv returned). No Asio, no parse beyond the first pair, no daemon.
struct Baseline {
  std::vector<std::int64_t> all_ns, first_packet_ns;
  std::uint64_t packets = 0;
};

Baseline run_bare(int datarefs, double rate, double seconds) {
  Baseline b;
  pb::xplane::testing::FakeOptions fo;
  fo.frame_hz = rate;
  fo.sequence_values = true;
  pb::xplane::testing::FakeXPlane sim(fo);
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(sim.port());
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // Requests are paced and the missing ones sent again, as the daemon's request pacer does: 2,000
  // back to back overflow the fake's receive buffer and loopback drops the rest.
  const auto warm_end = Clock::now() + std::chrono::seconds(30);
  for (auto subs = sim.subscriptions(); subs.size() < static_cast<std::size_t>(datarefs) && Clock::now() < warm_end;
       subs = sim.subscriptions()) {
    for (int i = 0; i < datarefs; ++i) {
      if (subs.count(i)) continue;
      auto req = pb::xplane::wire::encode_rref_request(static_cast<std::int32_t>(rate), i,
                                                       "sim/bench/value[" + std::to_string(i) + "]");
      if (req) sendto(fd, req->data(), req->size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
      if (i % 50 == 49) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (sim.subscriptions().size() != static_cast<std::size_t>(datarefs))
    std::fprintf(stderr, "baseline: only %zu of %d subscriptions reached the fake sim\n", sim.subscriptions().size(),
                 datarefs);
  timeval tv{0, 200'000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::vector<std::pair<std::uint64_t, std::int64_t>> got;  // packet, arrival
  got.reserve(static_cast<std::size_t>(rate * (datarefs / 183 + 1) * (seconds + 2)) + 64);
  const auto warm = Clock::now() + std::chrono::seconds(1);
  const auto end = warm + std::chrono::duration<double>(seconds);
  std::uint8_t buf[2048];
  while (Clock::now() < end) {
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    const auto at = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
    pb::xplane::wire::RrefResponse r;
    if (n <= 0 || pb::xplane::wire::RrefResponse::parse({buf, static_cast<std::size_t>(n)}, r) !=
                      pb::xplane::wire::Reject::none || r.size() == 0)
      continue;
    if (Clock::now() >= warm && got.size() < got.capacity())
      got.emplace_back(static_cast<std::uint64_t>(std::llround(r[0].value)), at);
  }
  close(fd);
  for (const auto& [k, at] : got) {
    const std::int64_t sent = sim.send_time(k);
    if (sent <= 0) continue;
    b.all_ns.push_back(at - sent);
    if (starts_frame(sim, k)) b.first_packet_ns.push_back(at - sent);
  }
  b.packets = got.size();
  return b;
}

// The generated panel wired as PanelHost wires it, on `io`: loaded from a file as the daemon
// loads one, its runtime built and started, the X-Plane bridge started and attached. Nothing
// (and the reason on stderr) when a step fails.
struct BenchPanel {
  Clock::time_point epoch;
  std::unique_ptr<pb::daemon::PanelRuntime> rt;
  std::unique_ptr<pb::daemon::XPlaneBridge> bridge;  // declared last: stopped and destroyed first
};

std::optional<BenchPanel> wire_bench_panel(boost::asio::io_context& io, int datarefs, std::uint16_t port, double rate,
                                           std::shared_ptr<pb::sim::OutputRecorder> recorder) {
  pb::Diagnostics diags;
  const fs::path file = fs::temp_directory_path() / ("pb-bench-panel-" + std::to_string(getpid()) + ".yaml");
  std::ofstream(file) << panel_yaml(datarefs, port, rate);
  auto panel = pb::config::load_panel(file.string(), diags);
  fs::remove(file);
  bool invalid = false;
  auto xcfg = panel ? pb::xplane::read_xplane_section(*panel, diags, &invalid) : std::nullopt;
  BenchPanel p;
  pb::daemon::PanelRuntime::Options ro;
  ro.epoch = p.epoch = Clock::now();
  ro.recorder = std::move(recorder);
  ro.sim_link = true;
  if (panel && xcfg) p.rt = pb::daemon::PanelRuntime::build(*panel, io, ro, diags);
  if (!p.rt) {
    std::fprintf(stderr, "%s", diags.format().c_str());
    return std::nullopt;
  }
  p.bridge = std::make_unique<pb::daemon::XPlaneBridge>(io, *xcfg);
  p.rt->start();
  if (auto why = p.bridge->start()) {
    std::fprintf(stderr, "%s\n", why->c_str());
    return std::nullopt;
  }
  p.bridge->attach(*p.rt);
  return p;
}

Result run_once(int datarefs, double rate, double seconds, bool fifo, bool record, int every) {
  Result res;
  pb::xplane::testing::FakeOptions fo;
  fo.frame_hz = rate;
  fo.sequence_values = true;
  fo.sequence_every = every;
  fo.fifo_priority = fifo ? 10 : 0;
  pb::xplane::testing::FakeXPlane sim(fo);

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
  auto wired = wire_bench_panel(io, datarefs, sim.port(), rate, recorder);
  if (!wired) return res;
  auto& rt = wired->rt;
  auto& bridge = *wired->bridge;

  auto work = boost::asio::make_work_guard(io);
  std::atomic<pid_t> loop_tid{0};
  std::thread loop([&] {
    loop_tid = static_cast<pid_t>(syscall(SYS_gettid));
    io.run();
  });
  if (fifo) {
    sched_param sp{};
    sp.sched_priority = 10;
    if (int e = pthread_setschedparam(loop.native_handle(), SCHED_FIFO, &sp))
      std::fprintf(stderr, "SCHED_FIFO refused: %s\n", std::strerror(e));
  }
  auto on_loop = [&](auto f) { return pb::bench::on_loop(io, f); };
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
  const std::uint64_t preempted0 = involuntary_switches(loop_tid);
  const double steal0 = steal_seconds();
  const double cpu0 = thread_cpu_seconds(loop.native_handle());
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const double cpu1 = thread_cpu_seconds(loop.native_handle());
  res.preempted = involuntary_switches(loop_tid) - preempted0;
  res.steal_s = steal_seconds() - steal0;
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
  pb::bench::stop_on_loop(io, work, loop, [&] {
    rt->stop();
    bridge.stop();
  });

  if (record) {
    const auto epoch_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(wired->epoch.time_since_epoch()).count();
    const auto t0_s = std::chrono::duration<double>(t0 - wired->epoch).count();
    for (const auto& r : stamps) {
      if (r.t < t0_s || r.t > t0_s + res.wall) continue;
      const auto k = std::llround(r.value);
      if (k < 0) continue;
      const std::int64_t sent = sim.send_time(static_cast<std::uint64_t>(k));
      if (sent <= 0) continue;
      const std::int64_t ns = epoch_ns + static_cast<std::int64_t>(r.t * 1e9) - sent;
      res.latency_ns.push_back(ns);
      if (starts_frame(sim, static_cast<std::uint64_t>(k))) res.first_packet_ns.push_back(ns);
    }
  }
  res.ok = subscribed;
  return res;
}

// --count FRAMES, for callgrind: no timing, no second thread of the bench's own. Once every
// dataref is subscribed the bench sends FRAMES frames (every value new in each, packed 183 pairs
// a packet as X-Plane packs them) from the fake's socket and runs the loop on this thread until
// each frame is in (the fake's own frames never start). Two runs' difference over the values
// between them is the instructions per value, start-up and subscription cancelled out:
//   valgrind --tool=callgrind --toggle-collect='*on_datagram*' bench_xplane_panel --count F
int count_mode(int datarefs, int frames) {
  using namespace pb;
  xplane::testing::FakeXPlane sim;
  sim.pause_data(true);  // every value the loop sees is one of the counted frames'
  boost::asio::io_context io;
  auto wired = wire_bench_panel(io, datarefs, sim.port(), 60, nullptr);
  if (!wired) return 1;
  auto& rt = wired->rt;
  auto& bridge = *wired->bridge;
  auto work = boost::asio::make_work_guard(io);
  const auto give_up = Clock::now() + std::chrono::minutes(5);  // valgrind is slow
  while (sim.subscriptions().size() < static_cast<std::size_t>(datarefs) && Clock::now() < give_up)
    io.run_for(std::chrono::milliseconds(50));
  const auto subs = sim.subscriptions();
  if (subs.size() != static_cast<std::size_t>(datarefs)) {
    std::fprintf(stderr, "only %zu of %d subscriptions reached the fake sim\n", subs.size(), datarefs);
    return 1;
  }
  auto values_in = [&] { return bridge.link().counters().values_in; };
  std::uint64_t expected = values_in();
  std::vector<xplane::wire::RrefPair> pairs;
  for (int f = 0; f < frames; ++f) {
    pairs.clear();
    for (const auto& [index, sub] : subs) pairs.push_back({index, static_cast<float>(f + 1)});
    for (std::size_t i = 0; i < pairs.size(); i += 183)
      sim.send_to_client(xplane::wire::encode_rref_response(
          std::span(pairs).subspan(i, std::min<std::size_t>(183, pairs.size() - i))));
    expected += pairs.size();
    while (values_in() < expected && Clock::now() < give_up) io.run_one_for(std::chrono::milliseconds(200));
  }
  std::printf("count mode: %d frames of %d values, %llu values in\n", frames, datarefs,
              static_cast<unsigned long long>(values_in()));
  rt->stop();
  bridge.stop();
  return values_in() >= expected ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && !std::strcmp(argv[1], "--count"))
    return count_mode(argc > 3 ? std::atoi(argv[3]) : 2000, argc > 2 ? std::atoi(argv[2]) : 20);
  pb::bench::XPlaneLoad load;
  int every = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (pb::bench::read_load_option(load, argv[i], argv[i + 1])) continue;
    if (!std::strcmp(argv[i], "--changing-every")) every = std::max(1, std::atoi(argv[i + 1]));
    else {
      std::fprintf(stderr, "usage: %s [--datarefs N] [--rate HZ] [--seconds S] [--fifo 0|1] [--changing-every M]\n",
                   argv[0]);
      return 2;
    }
  }
  auto [datarefs, rate, seconds, fifo] = load;

  Result plain = run_once(datarefs, rate, seconds, fifo, false, every);
  Result rec = run_once(datarefs, rate, seconds, fifo, true, every);
  Baseline bare = run_bare(datarefs, rate, seconds);
  if (!plain.ok || !rec.ok) return 1;
  auto pct = [](const Result& r) { return 100.0 * r.cpu / r.wall; };
  auto per_s = [](std::uint64_t n, const Result& r) { return static_cast<double>(n) / r.wall; };
  std::printf("bench_xplane_panel: %d datarefs -> %d animations -> %d sim outputs at %.0f Hz, %.1f s per pass, "
              "loop thread %s, %u CPUs online; %s\n",
              datarefs, datarefs, datarefs, rate, seconds, fifo ? "SCHED_FIFO" : "SCHED_OTHER",
              std::thread::hardware_concurrency(),
              every == 1 ? "every dataref changes every frame"
                         : ("one dataref in " + std::to_string(every) + " changes every frame").c_str());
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
  std::printf("| loop thread preempted, switches/s       |             | %10.1f |         |\n",
              per_s(rec.preempted, rec));
  std::printf("| CPU stolen by the hypervisor, ms/s      |             | %10.1f |         |\n",
              1e3 * rec.steal_s / rec.wall);
  std::printf("| dropped packets/pairs (all classes)     | %11llu | %10llu | 0       |\n",
              static_cast<unsigned long long>(plain.dropped), static_cast<unsigned long long>(rec.dropped));
  // Latency, beside the machine's floor for the same packets in the same run (see run_bare).
  std::printf("\n| latency, us                                        |    p50 |    p99 |    max | samples |\n");
  std::printf("|----------------------------------------------------|--------|--------|--------|---------|\n");
  auto row = [](const char* what, std::vector<std::int64_t>& v, const char* goal) {
    std::printf("| %-50s | %6.0f | %6.0f | %6.0f | %7zu |%s\n", what, percentile_us(v, 0.50), percentile_us(v, 0.99),
                percentile_us(v, 1.0), v.size(), goal);
  };
  row("send -> output write, every write", rec.latency_ns, " p99 goal 200");
  row("send -> output write, a frame's first packet", rec.first_packet_ns, "");
  row("baseline: send -> bare recv, every packet", bare.all_ns, "");
  row("baseline: send -> bare recv, a frame's first packet", bare.first_packet_ns, "");
  return 0;
}
