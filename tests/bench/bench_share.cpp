// The share link under load (issue 25): panel A's inputs -> its runtime -> A's share link ->
// a real mosquitto on loopback -> B's share link -> B's runtime -> B's device write, with two
// runtimes on two loops (threads) in one process, so one clock stamps both ends. Beside it, in
// the same run, the floor: a bare libmosquitto publisher and subscriber (what mosquitto_pub
// and mosquitto_sub do) sending the same values at the same rate through the same broker.
//
// Prints p50/p99 of A's input -> B's write, and the CPU of each side's loop thread per shared
// value, against the floor's. Not a test: machines here are noisy.
//
//   build-rel/bin/bench_share [seconds] [datarefs] [rate_hz]     (defaults 5 100 30)
#include <mosquitto.h>
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/host/share_bridge.hpp"
#include "daemon/runtime/panel_runtime.hpp"
#include "drivers/sim/sim_driver.hpp"
#include "links/mqtt/share_config.hpp"
#include "mosquitto_broker.hpp"
#include "thread_cpu.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double percentile_us(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))] * 1e6;
}

std::string share(std::uint16_t port) {
  return "share:\n  mqtt: { broker: \"127.0.0.1:" + std::to_string(port) + "\", publish: [bench/*], subscribe: [bench/*], "
         "min_period: 0.001 }\n";
}

// A: n axes, raw = value; B: n outputs, one per shared dataref.
std::string panel_a(int n, std::uint16_t port) {
  std::string y = "panel: bench-a\ndevices:\n  knobs:\n    driver: sim\n    channels:\n";
  for (int i = 0; i < n; ++i) y += "      k" + std::to_string(i) + ": { generate: silent }\n";
  y += "inputs:\n";
  for (int i = 0; i < n; ++i) y += "  - { from: knobs/k" + std::to_string(i) + ", to: bench/v" + std::to_string(i) + " }\n";
  return y + share(port);
}
std::string panel_b(int n, std::uint16_t port) {
  std::string y = "panel: bench-b\ndevices:\n  gauges: { driver: sim }\noutputs:\n";
  for (int i = 0; i < n; ++i) y += "  - { from: bench/v" + std::to_string(i) + ", to: gauges/g" + std::to_string(i) + " }\n";
  return y + share(port);
}

// One panel on a loop thread of its own, with its share link.
struct Side {
  boost::asio::io_context loop;
  std::shared_ptr<pb::sim::OutputRecorder> recorder = std::make_shared<pb::sim::OutputRecorder>();
  std::unique_ptr<pb::daemon::PanelRuntime> rt;
  std::unique_ptr<pb::daemon::ShareBridge> bridge;
  std::thread thread;
  bool build(const std::string& yaml, const std::string& name) {
    pb::Diagnostics d;
    auto panel = pb::config::load_panel_text(yaml, name + ".yaml", d);
    bool invalid = false;
    auto share = panel ? pb::mqtt::read_share_section(*panel, d, &invalid) : std::nullopt;
    if (!panel || !share) return std::fprintf(stderr, "%s", d.format().c_str()), false;
    recorder->keep_in_memory(false);
    pb::daemon::PanelRuntime::Options o;
    o.recorder = recorder;
    o.share_publish = share->publish;
    o.share_subscribe = share->subscribe;
    rt = pb::daemon::PanelRuntime::build(*panel, loop, o, d);
    if (!rt) return std::fprintf(stderr, "%s", d.format().c_str()), false;
    rt->start();
    bridge = std::make_unique<pb::daemon::ShareBridge>(loop, *share, panel->panel);
    bridge->attach(*rt);
    if (auto err = bridge->start()) return std::fprintf(stderr, "%s\n", err->c_str()), false;
    thread = std::thread([this] {
      auto work = boost::asio::make_work_guard(loop);
      loop.run();
    });
    return true;
  }
  template <class F>
  void on_loop(F f) {
    std::promise<void> done;
    boost::asio::post(loop, [&] {
      f();
      done.set_value();
    });
    done.get_future().wait();
  }
  void stop() {
    on_loop([&] {
      bridge->stop();
      rt->stop();
    });
    loop.stop();
    thread.join();
  }
};

struct Measured {
  std::vector<double> latency;  // seconds, per delivered value
  double cpu_a = 0, cpu_b = 0;  // seconds of each side's thread over the window
  std::uint64_t sent = 0, received = 0;
  double seconds = 0;
};

// The panels: A's values injected at `rate` (all n at once, each frame one new value per
// dataref), B's writes stamped by its recorder's observer.
Measured run_panels(std::uint16_t port, int n, double rate, double seconds) {
  Side a, b;
  Measured m;
  std::vector<Clock::time_point> sent_at(1 << 20);
  std::mutex mu;
  b.recorder->set_observer([&](double, const std::string&, const std::string&, double v) {
    const auto now = Clock::now();
    const auto k = static_cast<std::size_t>(v);
    if (v < 1 || k >= sent_at.size()) return;
    std::lock_guard g(mu);
    m.latency.push_back(std::chrono::duration<double>(now - sent_at[k]).count());
    ++m.received;
  });
  if (!b.build(panel_b(n, port), "b") || !a.build(panel_a(n, port), "a")) return m;
  std::this_thread::sleep_for(1s);  // both connected and subscribed
  auto& knobs = dynamic_cast<pb::sim::SimDriver&>(*a.rt->device("knobs"));
  std::vector<pb::sim::SimDriver::Injection> batch;
  for (int i = 0; i < n; ++i) batch.push_back({*knobs.input_channel("k" + std::to_string(i)), 0});
  const double cpu_a0 = thread_cpu_seconds(a.thread.native_handle()), cpu_b0 = thread_cpu_seconds(b.thread.native_handle());
  const auto t0 = Clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate);
  std::size_t k = 1;
  for (auto next = t0; Clock::now() - t0 < std::chrono::duration<double>(seconds); next += std::chrono::duration_cast<Clock::duration>(period)) {
    std::this_thread::sleep_until(next);
    a.on_loop([&] {
      for (auto& inj : batch) {
        if (k >= sent_at.size()) break;
        {
          std::lock_guard g(mu);
          sent_at[k] = Clock::now();
        }
        inj.second = static_cast<double>(k++);
      }
      knobs.inject(batch);
    });
  }
  std::this_thread::sleep_for(500ms);  // the last frame arrives
  m.cpu_a = thread_cpu_seconds(a.thread.native_handle()) - cpu_a0;
  m.cpu_b = thread_cpu_seconds(b.thread.native_handle()) - cpu_b0;
  m.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  m.sent = k - 1;
  a.stop();
  b.stop();
  return m;
}

// The floor: a bare libmosquitto publisher (its own loop thread) and subscriber, the same
// topics and payloads at the same rate.
Measured run_floor(std::uint16_t port, int n, double rate, double seconds) {
  Measured m;
  mosquitto_lib_init();
  struct Sub {
    std::mutex mu;
    std::vector<Clock::time_point>* sent_at;
    Measured* m;
  };
  std::vector<Clock::time_point> sent_at(1 << 20);
  Sub sub{{}, &sent_at, &m};
  mosquitto* s = mosquitto_new("bench-floor-sub", true, &sub);
  mosquitto* p = mosquitto_new("bench-floor-pub", true, nullptr);
  mosquitto_message_callback_set(s, [](mosquitto*, void* u, const mosquitto_message* msg) {
    const auto now = Clock::now();
    auto& sub = *static_cast<Sub*>(u);
    const double v = std::atof(std::string(static_cast<const char*>(msg->payload), msg->payloadlen).c_str());
    const auto k = static_cast<std::size_t>(v);
    if (v < 1 || k >= sub.sent_at->size()) return;
    std::lock_guard g(sub.mu);
    sub.m->latency.push_back(std::chrono::duration<double>(now - (*sub.sent_at)[k]).count());
    ++sub.m->received;
  });
  mosquitto_connect(s, "127.0.0.1", port, 10);
  mosquitto_connect(p, "127.0.0.1", port, 10);
  mosquitto_subscribe(s, nullptr, "floor/#", 0);
  std::atomic<bool> run{true};
  std::thread st([&] {
    while (run) mosquitto_loop(s, 10, 1);
  });
  std::thread pt([&] {
    while (run) mosquitto_loop(p, 10, 1);
  });
  std::this_thread::sleep_for(500ms);
  const double cpu_p0 = thread_cpu_seconds(pt.native_handle()), cpu_s0 = thread_cpu_seconds(st.native_handle());
  const auto t0 = Clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate);
  std::size_t k = 1;
  for (auto next = t0; Clock::now() - t0 < std::chrono::duration<double>(seconds); next += std::chrono::duration_cast<Clock::duration>(period)) {
    std::this_thread::sleep_until(next);
    for (int i = 0; i < n && k < sent_at.size(); ++i) {
      const std::string topic = "floor/bench/v" + std::to_string(i), payload = std::to_string(k);
      {
        std::lock_guard g(sub.mu);
        sent_at[k] = Clock::now();
      }
      ++k;
      mosquitto_publish(p, nullptr, topic.c_str(), static_cast<int>(payload.size()), payload.data(), 0, true);
    }
  }
  std::this_thread::sleep_for(500ms);
  // The publishing thread's CPU: the calls above run on this (the main) thread, the sends on pt.
  m.cpu_a = thread_cpu_seconds(pt.native_handle()) - cpu_p0;
  m.cpu_b = thread_cpu_seconds(st.native_handle()) - cpu_s0;
  m.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  m.sent = k - 1;
  run = false;
  st.join();
  pt.join();
  mosquitto_destroy(s);
  mosquitto_destroy(p);
  return m;
}

void print(const char* what, Measured& m) {
  const double per_value_a = m.sent ? m.cpu_a / static_cast<double>(m.sent) * 1e6 : 0;
  const double per_value_b = m.received ? m.cpu_b / static_cast<double>(m.received) * 1e6 : 0;
  std::printf("| %-38s | %8llu | %8llu | %7.0f | %7.0f | %5.2f %% | %5.2f %% | %6.1f | %6.1f |\n", what,
              static_cast<unsigned long long>(m.sent), static_cast<unsigned long long>(m.received),
              percentile_us(m.latency, 0.5), percentile_us(m.latency, 0.99), 100 * m.cpu_a / m.seconds,
              100 * m.cpu_b / m.seconds, per_value_a, per_value_b);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5;
  const int n = argc > 2 ? std::atoi(argv[2]) : 100;
  const double rate = argc > 3 ? std::atof(argv[3]) : 30;
  if (::access(pb::mqtt::testing::kMosquitto, X_OK) != 0) {
    std::fprintf(stderr, "bench_share: no broker at %s (apt-get install mosquitto)\n", pb::mqtt::testing::kMosquitto);
    return 1;
  }
  pb::mqtt::testing::MosquittoBroker broker;
  if (!broker.start()) {
    std::fprintf(stderr, "bench_share: mosquitto did not start: %s\n", broker.log().c_str());
    return 1;
  }
  std::printf("bench_share: %d datarefs x %.0f Hz for %.0f s through mosquitto on 127.0.0.1:%u\n\n", n, rate, seconds,
              broker.port());
  std::printf("| %-38s | %8s | %8s | %7s | %7s | %7s | %7s | %6s | %6s |\n", "path", "sent", "received", "p50 us",
              "p99 us", "CPU A", "CPU B", "us/v A", "us/v B");
  std::printf("|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n", std::string(40, '-').c_str(), std::string(10, '-').c_str(),
              std::string(10, '-').c_str(), std::string(9, '-').c_str(), std::string(9, '-').c_str(),
              std::string(9, '-').c_str(), std::string(9, '-').c_str(), std::string(8, '-').c_str(),
              std::string(8, '-').c_str());
  auto floor = run_floor(broker.port(), n, rate, seconds);
  print("floor: bare libmosquitto pub -> sub", floor);
  auto panels = run_panels(broker.port(), n, rate, seconds);
  print("A input -> A link -> B link -> B write", panels);
  std::printf("\ngoals: p99 <= 2000 us; <= 1 %% of a core on each side at 100 values x 30 Hz\n");
  return 0;
}
