// bench_home_cockpit: a whole home cockpit idling in one process (issue 16): what the daemon
// costs a Raspberry Pi while the sim runs and the pilot flies.
//   - a HID-style throttle quadrant (a sim twin reporting at 1 kHz, as a USB joystick's
//     interrupt endpoint does): 4 levers moving slowly (a sine over 20 s each, 10-bit counts:
//     most reports change nothing) and 16 buttons and switches (square waves of seconds);
//   - two rotary encoders turned now and then (quadrature lines, a detent every 0.5 s);
//   - 16 panel switches (toggles and momentaries, flipped every few seconds);
//   40 inputs in all, as in the example panels (config/examples/c172-throttle.yaml, pi-cockpit);
//   - 20 outputs: 14 servo needles from OBJ8 rotations (their values move, as in flight: a slow
//     sine each, set in the test X-Plane every 50 ms) and 6 annunciator lamps, each the
//     visibility of a block shown only while 48 conditions hold (bus powered, breakers in,
//     no failure...); 302 sim datarefs in all, every one an output depends on (the runtime
//     subscribes to nothing else), from the test X-Plane (tests/links/xplane/udp/fake_xplane)
//     at 30 Hz over real UDP on 127.0.0.1.
// The levers are 10-bit counts (resolution: 1), so a report that changes no count delivers
// nothing, as the HID driver does. Measured: the loop thread's CPU (CLOCK_THREAD_CPUTIME_ID) over the run, as % of one core,
// and what it handled. Release build:
//   cmake -S . -B build-rel -G Ninja -DCMAKE_BUILD_TYPE=Release && cmake --build build-rel --target bench_home_cockpit
//   build-rel/bin/bench_home_cockpit [seconds=20] [read_every_ms]
// read_every_ms: the quadrant's key of that name (its reports drained every N ms, as a HID
// device so set is; absent: the key's default, 8): the quadrant's reads per second are printed
// beside the CPU.
// Goal: <= 0.3 % of one core.
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <time.h>

#include <algorithm>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <string>
#include <thread>
#include <atomic>

#include "daemon/runtime/panel_runtime.hpp"
#include "daemon/host/xplane_bridge.hpp"
#include "fake_xplane.hpp"
#include "thread_cpu.hpp"
#include "wakeup_floor.hpp"
#include "loop_thread.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::string n(int i) { return std::to_string(i); }

constexpr int kNeedles = 14, kLamps = 6, kConditions = 48;  // 14 + 6 x 48 = 302 sim datarefs
// The sim datarefs: needle i's value; condition k of lamp j.
std::string value_ref(int i) { return "sim/bench/needle[" + n(i) + "]"; }
std::string part_ref(int j, int k) { return "sim/bench/part[" + n(j * kConditions + k) + "]"; }
float needle_value(int i, double t) { return 100.0f + 50.0f * static_cast<float>(std::sin(t / (10.0 + i))); }

std::string panel_yaml(std::uint16_t port, int read_every_ms) {
  std::string y = "panel: home-cockpit\n"
                  "sim:\n"
                  "  xplane: { host: 127.0.0.1, port: " + n(port) + ", rate_hz: 30, stale_after: 5 }\n"
                  "devices:\n"
                  "  quadrant:\n    driver: sim\n    rate_hz: 1000\n" +
       (read_every_ms >= 0 ? "    read_every_ms: " + n(read_every_ms) + "\n" : std::string()) + "    channels:\n";
  for (int i = 0; i < 4; ++i)
    y += "      axis." + n(i) + ": { generate: sine, period: 20, phase: 0." + n(2 * i) + ", min: 0, max: 1023, rate_hz: 1000, resolution: 1 }\n";
  for (int i = 0; i < 16; ++i) y += "      button." + n(i + 1) + ": { generate: square, period: " + n(3 + i) + " }\n";
  y += "  knobs:\n    driver: sim\n    channels:\n";
  for (int e = 0; e < 2; ++e)
    y += "      enc" + n(e) + ".a: { generate: square, period: 2 }\n"
         "      enc" + n(e) + ".b: { generate: square, period: 2, phase: 0.25 }\n";
  y += "  switches:\n    driver: sim\n    channels:\n";
  for (int i = 0; i < 16; ++i) y += "      sw." + n(i) + ": { generate: square, period: " + n(5 + i) + " }\n";
  y += "  gauges: { driver: sim }\n"
       "inputs:\n";
  const char* levers[] = {"throttle_ratio[0]", "prop_ratio[0]", "mixture_ratio[0]", "flap_ratio"};
  for (int i = 0; i < 4; ++i)
    y += "  - { from: quadrant/axis." + n(i) + ", to: \"sim/cockpit2/controls/" + levers[i] +
         "\", calibrate: [[0, 0], [1023, 1]], min_change: 0.002 }\n";
  for (int i = 0; i < 16; ++i)
    y += "  - { from: quadrant/button." + n(i + 1) + ", to: \"sim/bench/button[" + n(i) + "]\", mode: momentary }\n";
  for (int e = 0; e < 2; ++e)
    y += "  - { encoder: { a: knobs/enc" + n(e) + ".a, b: knobs/enc" + n(e) + ".b, min: 0, max: 359, wrap: true }, "
         "to: \"sim/bench/knob[" + n(e) + "]\" }\n";
  for (int i = 0; i < 16; ++i)
    y += "  - { from: switches/sw." + n(i) + ", to: \"sim/bench/switch[" + n(i) + "]\"" +
         (i % 2 ? ", mode: toggle" : "") + " }\n";
  y += "animations:\n";
  for (int i = 0; i < kNeedles; ++i)
    y += "  needle" + n(i) + ":\n    anim: |\n      ANIM_begin\n        ANIM_rotate 0 0 -1 0 300 0 200 " + value_ref(i) +
         "\n      ANIM_end\n";
  for (int j = 0; j < kLamps; ++j) {
    y += "  annunciator" + n(j) + ":\n    anim: |\n      ANIM_begin\n";
    for (int k = 0; k < kConditions; ++k) y += "        ANIM_hide 0 0.5 " + part_ref(j, k) + "\n";
    y += "      ANIM_end\n";
  }
  y += "outputs:\n";
  for (int i = 0; i < kNeedles; ++i)
    y += "  - { from: needle" + n(i) + ".rotation, to: gauges/servo." + n(i) +
         ", calibrate: [[0, 1000], [300, 2000]], slew: 300, park: 0 }\n";
  for (int j = 0; j < kLamps; ++j) y += "  - { from: annunciator" + n(j) + ".visible, to: gauges/lamp." + n(j) + " }\n";
  return y;
}

// Now as HH:MM:SS.uuuuuu of the local time, as `strace -tt` prints it.
std::string wall_clock_now() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  tm local{};
  localtime_r(&ts.tv_sec, &local);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02d:%02d:%02d.%06ld", local.tm_hour, local.tm_min, local.tm_sec, ts.tv_nsec / 1000);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 20.0;
  const int read_every_ms = argc > 2 ? std::atoi(argv[2]) : -1;  // -1: the key absent, its default
  pb::xplane::testing::FakeOptions fo;
  fo.frame_hz = 30;
  pb::xplane::testing::FakeXPlane sim(fo);
  for (int i = 0; i < kNeedles; ++i) sim.set_value(value_ref(i), needle_value(i, 0));
  for (int j = 0; j < kLamps; ++j)
    for (int k = 0; k < kConditions; ++k) sim.set_value(part_ref(j, k), 1.0f);
  pb::Diagnostics diags;
  auto panel = pb::config::load_panel_text(panel_yaml(sim.port(), read_every_ms), "home-cockpit.yaml", diags);
  bool invalid = false;
  auto xcfg = panel ? pb::xplane::read_xplane_section(*panel, diags, &invalid) : std::nullopt;
  if (!panel || !xcfg) {
    std::fputs(diags.format().c_str(), stderr);
    return 1;
  }
  boost::asio::io_context io;
  pb::daemon::PanelRuntime::Options ro;
  ro.sim_link = true;
  auto rt = pb::daemon::PanelRuntime::build(*panel, io, ro, diags);
  if (!rt) {
    std::fputs(diags.format().c_str(), stderr);
    return 1;
  }
  pb::daemon::XPlaneBridge bridge(io, *xcfg);
  if (auto why = bridge.start()) {
    std::fprintf(stderr, "%s\n", why->c_str());
    return 1;
  }
  bridge.attach(*rt);
  rt->start();
  auto work = boost::asio::make_work_guard(io);
  std::atomic<long> loop_tid{0};
  std::thread loop([&] {
    loop_tid = syscall(SYS_gettid);
    io.run();
  });
  auto on_loop = [&](auto f) { return pb::bench::on_loop(io, f); };
  const std::size_t datarefs = on_loop([&] { return rt->sim_datarefs().size(); });
  const auto until = Clock::now() + std::chrono::seconds(30);
  while (sim.subscriptions().size() < datarefs && Clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::seconds(1));

  auto counters = [&] {
    std::uint64_t samples = 0, writes = 0;
    for (const char* d : {"quadrant", "knobs", "switches"}) samples += rt->device(d)->counters().samples_in;
    writes = rt->device("gauges")->counters().writes_out;
    return std::make_tuple(samples, writes, bridge.link().counters().values_in, rt->device("quadrant")->counters().reads);
  };
  const auto [s0, w0, v0, r0] = on_loop(counters);
  const double cpu0 = thread_cpu_seconds(loop.native_handle());
  const auto t0 = Clock::now();
  const std::string from = wall_clock_now();
  // In flight: the needles' values move (X-Plane sends them at 30 Hz whether they move or not).
  for (auto t = t0; t < t0 + std::chrono::duration<double>(seconds); t = Clock::now()) {
    const double at = std::chrono::duration<double>(t - t0).count();
    for (int i = 0; i < kNeedles; ++i) sim.set_value(value_ref(i), needle_value(i, at));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double cpu = thread_cpu_seconds(loop.native_handle()) - cpu0;
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const std::string to = wall_clock_now();
  const auto [s1, w1, v1, r1] = on_loop(counters);
  pb::bench::stop_on_loop(io, work, loop, [&] {
    rt->stop();
    bridge.stop();
  });

  // The machine's floor for the goal's 200 wake-ups a second, in the same run.
  const double floor = wakeup_floor_percent(200, std::min(seconds, 5.0));

  std::printf("bench_home_cockpit: 40 inputs (4 levers sampled at 1 kHz, 16 buttons, 2 encoders, 16 switches), "
              "20 outputs, %zu sim datarefs at 30 Hz, quadrant read_every_ms %s, %.1f s\n", datarefs,
              read_every_ms >= 0 ? std::to_string(read_every_ms).c_str() : "default", wall);
  std::printf("| measure | value | goal |\n|---|---|---|\n");
  std::printf("| input samples delivered | %.0f /s | |\n", static_cast<double>(s1 - s0) / wall);
  std::printf("| sim values received | %.0f /s | |\n", static_cast<double>(v1 - v0) / wall);
  std::printf("| output writes | %.0f /s | |\n", static_cast<double>(w1 - w0) / wall);
  std::printf("| quadrant reads (loop wake-ups) | %.0f /s | |\n", static_cast<double>(r1 - r0) / wall);
  std::printf("| loop thread CPU | %.3f %% of one core | <= 0.3 %% |\n", 100.0 * cpu / wall);
  std::printf("| this machine's floor: a bare Asio timer waking 200 times a second | %.3f %% of one core | |\n", floor);
  std::printf("| loop thread CPU above that floor | %.3f %% of one core | |\n", 100.0 * cpu / wall - floor);
  // For scripts/counted-figures.sh: which thread is the loop and when the window was, in the
  // form `strace -tt` stamps its lines (the fake X-Plane's thread wakes as often as the loop).
  std::printf("strace window: loop thread %ld from %s to %s\n", loop_tid.load(), from.c_str(), to.c_str());
  return 0;
}
