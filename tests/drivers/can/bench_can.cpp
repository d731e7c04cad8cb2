// How many frames per second the CAN driver reads, decodes and delivers: a socketpair carries
// 16-byte can_frames from a sender thread to CanDriver (the same path as a raw socket after the
// kernel); each frame changes all four of its signals (two Intel, two Motorola), so every frame
// is four samples. Prints frames/s wall and per CPU second of the loop thread; no pass/fail
// (goal: >= 800,000 frames/s).
//   build/bin/bench_can [frames]
#include <time.h>

#include <boost/asio/io_context.hpp>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "config/yaml_reader.hpp"
#include "drivers/can/can_driver.hpp"
#include "tests/drivers/can/can_test_peer.hpp"

namespace {

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

struct Sink : pb::drivers::DriverEvents {
  std::uint64_t samples = 0;
  double sum = 0;
  void on_sample(pb::drivers::ChannelId, double v, pb::drivers::Clock::time_point) override {
    ++samples;
    sum += v;
  }
  void on_state(pb::drivers::DeviceState, std::string_view) override {}
};

}  // namespace

int main(int argc, char** argv) {
  using namespace pb;
  const long frames = argc > 1 ? std::atol(argv[1]) : 2000000;
  Diagnostics d;
  config::MapReader r(YAML::Load("interface: bench0\nsignals:\n"
                                 "  - { name: a, id: 0x100, start_bit: 0, length: 16 }\n"
                                 "  - { name: b, id: 0x100, start_bit: 16, length: 12, signed: true, scale: 0.1 }\n"
                                 "  - { name: c, id: 0x100, start_bit: 39, length: 16, byte_order: motorola }\n"
                                 "  - { name: e, id: 0x100, start_bit: 55, length: 8, byte_order: motorola }\n"),
                      "bench.yaml", d, "devices.bench");
  auto s = can::parse_can_settings(r);
  if (!s) {
    std::fprintf(stderr, "%s\n", d.format().c_str());
    return 1;
  }
  can::testing::PairOpener pairs;
  can::CanDriver driver("bench", *s, pairs.opener());
  for (const char* n : {"a", "b", "c", "e"}) driver.bind_input(n);
  boost::asio::io_context loop;
  Sink sink;
  driver.start(loop, sink);
  const int peer = *pairs.peer;
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = thread_cpu_s();
  std::thread sender([&] {
    can_frame f{};
    f.can_id = 0x100;
    f.len = 8;
    for (long i = 0; i < frames; ++i) {
      const auto v = static_cast<std::uint8_t>(i);
      for (auto& b : f.data) b = static_cast<std::uint8_t>(b + v + 1);  // every signal changes
      if (::write(peer, &f, sizeof f) != static_cast<ssize_t>(sizeof f)) std::abort();
    }
  });
  while (driver.counters().samples_in < static_cast<std::uint64_t>(frames)) loop.run_one();
  const double cpu = thread_cpu_s() - c0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sender.join();
  std::printf("frames      %ld (4 signals each, %llu samples delivered, %llu dropped)\n", frames,
              static_cast<unsigned long long>(sink.samples), static_cast<unsigned long long>(driver.counters().dropped));
  std::printf("wall        %.3f s  -> %.0f frames/s\n", wall, static_cast<double>(frames) / wall);
  std::printf("loop CPU    %.3f s  -> %.0f frames per CPU second (%.0f ns/frame)\n", cpu,
              static_cast<double>(frames) / cpu, cpu * 1e9 / static_cast<double>(frames));
  driver.stop();
  return sink.sum == -1 ? 1 : 0;  // keeps the sum observable
}
