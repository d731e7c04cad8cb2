// scripts/soak.sh: a panel with every family this machine hosts without hardware (sim devices
// with every fault kind, a real libmodbus server, the fake X-Plane), run as a real process for
// --seconds while the panel file is rewritten and reloaded every 10 s (every fifth version
// broken), X-Plane is restarted every 30 s (the fake closed and opened again on its port) and
// the Modbus server is killed and restarted every 45 s. Measured from outside (/proc, the
// systemd notify socket, the --record file) and judged at the end:
//   - resident memory grows by at most 1 MB from the first minute to the end;
//   - open fds and threads do not grow (the most of the last fifth <= the most of the first
//     fifth after the first minute: a Modbus socket reopened is not a leak, a growing count is);
//   - the loop never misses the watchdog (WATCHDOG_USEC=4 s, pinged every 2 s by the loop);
//   - the recording passes the output checker (tests/support/recording_check);
//   - the daemon exits 0 on SIGTERM at the end.
// Prints one table and exits 1 if any of these fails.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "fake_xplane.hpp"
#include "support/child_process.hpp"
#include "support/recording_check.hpp"
#include "support/test_server.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// The watchdog the daemon is run with: it pings every half of it from its loop. Stricter than
// the unit's WatchdogSec=10s, and still far above a loop turn on a machine busy with a build.
constexpr long kWatchdogUsec = 4'000'000;
constexpr double kWatchdogSeconds = kWatchdogUsec / 1e6;

// Every fifth version of the panel file is broken: the daemon must keep the last good one.
bool broken_version(int version) { return version % 5 == 4; }

std::string panel_text(std::uint16_t xp_port, int mb_port, int version) {
  // A tab in the indentation.
  if (broken_version(version)) return "panel: soak\ndevices:\n\tbroken: { driver: sim }\n";
  const std::string slew = std::to_string(1500 + 500 * (version % 2));  // versions differ
  return "panel: soak\n"
         "sim:\n"
         "  xplane: { host: 127.0.0.1, port: " + std::to_string(xp_port) + ", rate_hz: 20, stale_after: 1 }\n"
         "devices:\n"
         "  levers:\n"
         "    driver: sim\n"
         "    channels:\n"
         "      throttle: { generate: sine, period: 4, min: 0, max: 1000 }\n"
         "      flaps: { generate: steps, steps: [[0, 0], [2, 500], [5, 1000]] }\n"
         "      gear: { generate: square, period: 3 }\n"
         "    faults:\n"
         "      - { kind: dropout, at: 1.5, duration: 1 }\n"
         "      - { kind: stuck, at: 3, duration: 1, channel: throttle }\n"
         "      - { kind: noise, at: 5, duration: 1, amount: 20 }\n"
         "      - { kind: latency, at: 7, duration: 1, amount: 0.05 }\n"
         "  gauges: { driver: sim, outputs: [servo.thr, servo.flaps, servo.asi, servo.oil, lamp.gear] }\n"
         "  plc:\n"
         "    driver: modbus\n"
         "    tcp: { host: 127.0.0.1, port: " + std::to_string(mb_port) + " }\n"
         "    response_timeout_ms: 200\n"
         "    reconnect: { first_ms: 50, max_ms: 500 }\n"
         "    channels:\n"
         "      - { name: oil, table: holding, address: 0, poll_hz: 20 }\n"
         "      - { name: needle, table: holding, address: 10, direction: output }\n"
         "inputs:\n"
         "  - { from: levers/throttle, to: \"sim/cockpit2/engine/actuators/throttle_ratio[0]\", calibrate: [[0, 0], [1000, 1]] }\n"
         "  - { from: levers/flaps, to: sim/flaps, calibrate: [[0, 0], [1000, 1]] }\n"
         "  - { from: levers/gear, to: sim/gear }\n"
         "  - { from: plc/oil, to: panel/oil }\n"
         "animations:\n"
         "  asi:\n"
         "    anim: |\n"
         "      ANIM_begin\n"
         "        ANIM_rotate 0 0 -1 0 300 0 200 sim/cockpit2/gauges/indicators/airspeed_kts_pilot\n"
         "      ANIM_end\n"
         "outputs:\n"
         "  - { from: \"sim/cockpit2/engine/actuators/throttle_ratio[0]\", to: gauges/servo.thr, "
         "calibrate: [[0, 1000], [1, 2000]], park: 0, slew: " + slew + " }\n"
         "  - { from: sim/flaps, to: gauges/servo.flaps, calibrate: [[0, 1000], [1, 2000]], park: 0 }\n"
         "  - { from: asi.rotation, to: gauges/servo.asi, calibrate: [[0, 1000], [300, 2000]], park: 0, slew: 2000 }\n"
         "  - { from: panel/oil, to: gauges/servo.oil, calibrate: [[0, 1000], [100, 2000]], park: 0 }\n"
         "  - { from: sim/gear, to: gauges/lamp.gear }\n"
         "  - { from: asi.rotation, to: plc/needle, calibrate: [[0, 0], [300, 3000]], park: 0 }\n";
}

void write_file(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".new";
  std::ofstream(tmp) << text;
  fs::rename(tmp, p);  // the daemon never reads half a file
}

long count_entries(const fs::path& dir) {
  std::error_code ec;
  long n = 0;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) ++n;
  return n;
}

long rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

struct Sample {
  double t;
  long rss_kb, fds, threads;
};

// The notify socket the daemon pings (NOTIFY_SOCKET): the longest gap between WATCHDOG=1.
class NotifySocket {
 public:
  explicit NotifySocket(const fs::path& path) : path_(path) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("soak: cannot bind the notify socket " + path.string() + ": " + std::strerror(errno));
  }
  ~NotifySocket() { ::close(fd_); }
  void drain(Clock::time_point now) {
    char buf[4096];
    for (;;) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf - 1, 0);
      if (n <= 0) return;
      buf[n] = 0;
      if (std::strstr(buf, "WATCHDOG=1")) {
        if (last_ != Clock::time_point{}) max_gap_ = std::max(max_gap_, std::chrono::duration<double>(now - last_).count());
        last_ = now;
        ++pings_;
      }
    }
  }
  double max_gap() const { return max_gap_; }
  long pings() const { return pings_; }

 private:
  fs::path path_;
  int fd_ = -1;
  Clock::time_point last_{};
  double max_gap_ = 0;
  long pings_ = 0;
};

struct Args {
  double seconds = 3600;
  std::string panelbridge = PB_BINARY_DIR "/bin/panelbridge";
  std::string workdir;
};

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error("soak: " + k + " needs a value");
      return argv[++i];
    };
    if (k == "--seconds") a.seconds = std::stod(value());
    else if (k == "--panelbridge") a.panelbridge = value();
    else if (k == "--workdir") a.workdir = value();
    else throw std::runtime_error("soak: unknown option " + k + " (valid: --seconds N, --panelbridge PATH, --workdir DIR)");
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv);
  const fs::path dir = args.workdir.empty() ? fs::temp_directory_path() / ("pb-soak-" + std::to_string(::getpid()))
                                            : fs::path(args.workdir);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cfg = dir / "soak.yaml", rec = dir / "soak.jsonl", sock = dir / "notify";

  pb::xplane::testing::FakeOptions xo;
  xo.frame_hz = 30;
  auto xp = std::make_unique<pb::xplane::testing::FakeXPlane>(xo);
  xo.port = xp->port();
  auto set_sim = [](pb::xplane::testing::FakeXPlane& s) { s.set_value("sim/cockpit2/gauges/indicators/airspeed_kts_pilot", 120.0f); };
  set_sim(*xp);
  auto mb = pb::modbus::testing::TestServer::tcp();
  mb->set_holding(0, {42});
  if (!mb->start()) throw std::runtime_error("soak: the Modbus server did not start");

  int version = 0;
  write_file(cfg, panel_text(xo.port, mb->port(), version));
  NotifySocket notify(sock);
  pb::test::ChildProcess daemon({args.panelbridge, "run", "--config", cfg.string(), "--record", rec.string()},
                                {"NOTIFY_SOCKET=" + sock.string(), "WATCHDOG_USEC=" + std::to_string(kWatchdogUsec)});
  const pid_t pid = daemon.pid();
  const auto t0 = Clock::now();
  auto since = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  std::vector<Sample> samples;
  int reloads = 0, broken = 0, xp_restarts = 0, mb_restarts = 0;
  double next_reload = 10, next_xp = 30, next_mb = 45, mb_up_at = -1, next_sample = 0;
  bool died = false;
  while (since() < args.seconds) {
    std::this_thread::sleep_for(100ms);
    notify.drain(Clock::now());
    const double t = since();
    if (daemon.wait(0ms) != -1) {
      died = true;
      break;
    }
    if (t >= next_reload) {
      ++version;
      write_file(cfg, panel_text(xo.port, mb->port(), version));
      daemon.signal(SIGHUP);
      ++reloads;
      if (broken_version(version)) ++broken;
      next_reload += 10;
    }
    if (t >= next_xp) {
      xp.reset();  // the socket closes: datagrams to it now bounce
      std::this_thread::sleep_for(500ms);
      try {
        xp = std::make_unique<pb::xplane::testing::FakeXPlane>(xo);
      } catch (const std::exception& e) {
        throw std::runtime_error("soak: X-Plane stand-in restart on port " + std::to_string(xo.port) + " at " +
                                 std::to_string(t) + " s: " + e.what());
      }
      set_sim(*xp);
      ++xp_restarts;
      next_xp += 30;
    }
    if (t >= next_mb) {
      mb->stop();
      mb_up_at = t + 3;
      next_mb += 45;
    }
    if (mb_up_at >= 0 && t >= mb_up_at) {
      mb->clear();  // a restarted device lost its registers
      mb->set_holding(0, {42});
      if (!mb->start()) throw std::runtime_error("soak: the Modbus server did not restart");
      ++mb_restarts;
      mb_up_at = -1;
    }
    if (t >= next_sample) {
      const fs::path proc = "/proc/" + std::to_string(pid);
      samples.push_back({t, rss_kb(pid), count_entries(proc / "fd"), count_entries(proc / "task")});
      next_sample += 5;
    }
  }
  notify.drain(Clock::now());
  int rc = -1;
  if (!died) {
    daemon.signal(SIGTERM);
    rc = daemon.wait(30s);
  }

  // Judge.
  std::vector<std::string> failures;
  if (died) failures.push_back("the daemon died at " + std::to_string(since()) + " s:\n" + daemon.err());
  else if (rc != 0) failures.push_back("the daemon exited " + std::to_string(rc) + " on SIGTERM");
  const double warm = std::min(60.0, args.seconds / 5);
  std::vector<Sample> after;
  for (const auto& s : samples)
    if (s.t >= warm) after.push_back(s);
  long rss_warm = 0, rss_end = 0, fds_first = 0, fds_last = 0, thr_first = 0, thr_last = 0;
  if (after.size() >= 2) {
    rss_warm = after.front().rss_kb;
    rss_end = after.back().rss_kb;
    const std::size_t fifth = std::max<std::size_t>(1, after.size() / 5);
    for (std::size_t i = 0; i < after.size(); ++i) {
      const bool first = i < fifth, last = i >= after.size() - fifth;
      if (first) fds_first = std::max(fds_first, after[i].fds), thr_first = std::max(thr_first, after[i].threads);
      if (last) fds_last = std::max(fds_last, after[i].fds), thr_last = std::max(thr_last, after[i].threads);
    }
    if (rss_end - rss_warm > 1024)
      failures.push_back("resident memory grew by " + std::to_string(rss_end - rss_warm) + " kB after the first minute (limit 1024)");
    if (fds_last > fds_first)
      failures.push_back("open fds grew: " + std::to_string(fds_first) + " -> " + std::to_string(fds_last));
    if (thr_last > thr_first)
      failures.push_back("threads grew: " + std::to_string(thr_first) + " -> " + std::to_string(thr_last));
  } else if (!died) {
    failures.push_back("too few samples (run for 30 s or more)");
  }
  if (notify.pings() < 2) failures.push_back("the daemon never pinged the watchdog (NOTIFY_SOCKET)");
  if (notify.max_gap() > kWatchdogSeconds)
    failures.push_back("the loop missed the watchdog: " + std::to_string(notify.max_gap()) + " s between pings (limit " +
                       std::to_string(kWatchdogSeconds) + " s)");
  const auto problems = pb::recording::check_recording_file(rec.string());
  if (!problems.empty()) failures.push_back("the recording breaks the output guarantee:\n" + pb::recording::describe(problems));
  long lines = 0;
  {
    std::ifstream in(rec);
    std::string l;
    while (std::getline(in, l)) ++lines;
  }

  std::printf("soak: %.0f s, %d reloads (%d of a broken file), %d X-Plane restarts, %d Modbus restarts\n",
              since(), reloads, broken, xp_restarts, mb_restarts);
  std::printf("%-34s %12s\n", "figure", "value");
  std::printf("%-34s %9ld kB\n", "resident memory after warm-up", rss_warm);
  std::printf("%-34s %9ld kB\n", "resident memory at the end", rss_end);
  std::printf("%-34s %5ld -> %ld\n", "open fds (most, first/last fifth)", fds_first, fds_last);
  std::printf("%-34s %5ld -> %ld\n", "threads (most, first/last fifth)", thr_first, thr_last);
  std::printf("%-34s %9.3f s (%ld pings)\n", "longest gap between watchdog pings", notify.max_gap(), notify.pings());
  std::printf("%-34s %12ld\n", "recorded lines", lines);
  std::printf("%-34s %12zu\n", "output guarantee problems", problems.size());
  for (const auto& f : failures) std::printf("FAIL: %s\n", f.c_str());
  if (failures.empty()) {
    std::printf("soak: passed\n");
    fs::remove_all(dir);
    return 0;
  }
  std::printf("soak: failed (files kept in %s)\n", dir.c_str());
  return 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "%s\n", e.what());
  return 2;
}
