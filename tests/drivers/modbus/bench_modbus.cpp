// bench_modbus: polls/s and latency through the driver against a bare libmodbus loop that
// reads the same registers from the same server in the same run.
//
// Latency is measured the same way for both: from the moment the server handles the request
// (it stamps steady_clock into registers 0..3 as a u64) to the moment the value reaches the
// consumer (after modbus_read_registers returns, or in DriverEvents::on_sample on the loop).
//
// RTU runs over a socat pty pair, which has no baud pacing: bytes move at memory speed, so
// the "115200" there is nominal. To compare against the line rate the benchmark also runs a
// paced pass, where the server waits the wire time of both frames (request 8 bytes, reply
// 5 + 2N bytes, 10 bits per character, two 3.5-character silences) before replying.
#include <modbus.h>
#include <unistd.h>

#include <time.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drivers/modbus/modbus_driver.hpp"
#include "support/event_recorder.hpp"
#include "support/socat_pair.hpp"
#include "support/test_server.hpp"

using namespace pb::modbus;
using namespace pb::modbus::testing;
using Clock = std::chrono::steady_clock;

namespace {

long long now_ns() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }

void stamp(TestServer& s) {
  const auto t = std::uint64_t(now_ns());
  auto* r = s.holding_registers_unlocked();
  for (int i = 0; i < 4; ++i) r[i] = std::uint16_t(t >> (48 - 16 * i));
}

struct Result {
  double polls_per_s = 0;
  double p50_us = 0;
  double p99_us = 0;
  double cpu_us = 0;  // process CPU time per poll (client, server and loop threads together)
};

double cpu_now_us() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e6 + double(ts.tv_nsec) / 1e3;
}

// The pass with the median throughput of several: the machine is shared, and one pass can
// lose the CPU to something else.
Result median(std::vector<Result> r) {
  std::sort(r.begin(), r.end(), [](const Result& a, const Result& b) { return a.polls_per_s < b.polls_per_s; });
  return r[r.size() / 2];
}

Result summarize(std::vector<double> lat_us, std::uint64_t polls, double seconds) {
  Result r;
  r.polls_per_s = double(polls) / seconds;
  if (!lat_us.empty()) {
    std::sort(lat_us.begin(), lat_us.end());
    r.p50_us = lat_us[lat_us.size() / 2];
    r.p99_us = lat_us[std::min(lat_us.size() - 1, lat_us.size() * 99 / 100)];
  }
  return r;
}

// `hz` 0: back to back; otherwise one poll per period, like a driver channel's poll_hz.
Result bare_loop(modbus_t* ctx, int registers, double seconds, double hz = 0) {
  std::vector<std::uint16_t> regs(static_cast<std::size_t>(registers));
  std::vector<double> lat;
  std::uint64_t polls = 0;
  modbus_set_slave(ctx, 1);
  if (modbus_connect(ctx) == -1) {
    std::fprintf(stderr, "bare loop: connect failed: %s\n", modbus_strerror(errno));
    return {};
  }
  modbus_set_response_timeout(ctx, 1, 0);
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  const auto t0 = Clock::now();
  const double cpu0 = cpu_now_us();
  auto next = Clock::now();
  while (Clock::now() < end) {
    if (hz > 0) {
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
      std::this_thread::sleep_until(next);
    }
    if (modbus_read_registers(ctx, 0, registers, regs.data()) != registers) continue;
    const std::uint64_t s = (std::uint64_t(regs[0]) << 48) | (std::uint64_t(regs[1]) << 32) |
                            (std::uint64_t(regs[2]) << 16) | regs[3];
    lat.push_back(double(now_ns() - (long long)s) / 1000.0);
    ++polls;
  }
  const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = cpu_now_us() - cpu0;
  modbus_close(ctx);
  modbus_free(ctx);
  auto r = summarize(std::move(lat), polls, dt);
  r.cpu_us = polls ? cpu / double(polls) : 0;
  return r;
}

class LatencySink : public pb::drivers::DriverEvents {
 public:
  void on_sample(pb::drivers::ChannelId c, double v, pb::drivers::Clock::time_point) override {
    if (c != 0) return;
    const double us = double(now_ns() - (long long)v) / 1000.0;
    std::lock_guard lk(m);
    if (recording) lat.push_back(us);
    ++samples;
  }
  void on_state(pb::drivers::DeviceState, std::string_view) override {}
  std::mutex m;
  std::vector<double> lat;
  bool recording = false;
  std::uint64_t samples = 0;
};

Result through_driver(TestServer& server, ModbusSettings settings, int registers, double seconds, double hz = 0) {
  ChannelSettings st;
  st.name = "stamp";
  st.table = Table::holding;
  st.address = 0;
  st.type = ValueType::u64;
  st.poll_hz = hz > 0 ? hz : 1e6;  // 1e6: always due, as fast as the bus goes, like the bare loop
  settings.channels.push_back(st);
  for (int a = 4; a < registers; ++a) {
    ChannelSettings c = st;
    c.name = "r" + std::to_string(a);
    c.address = a;
    c.type = ValueType::u16;
    settings.channels.push_back(c);
  }
  settings.units = {{1, ""}};
  settings.response_timeout = std::chrono::milliseconds(1000);
  LatencySink sink;
  LoopThread loop;
  ModbusDriver d("bench", settings);
  for (const auto& c : settings.channels) (void)d.bind_input(c.name);
  d.start(loop.io, sink);
  eventually([&] { std::lock_guard lk(sink.m); return sink.samples > 10; });
  {
    std::lock_guard lk(sink.m);
    sink.recording = true;
  }
  const auto before = server.requests(3);
  const auto t0 = Clock::now();
  const double cpu0 = cpu_now_us();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const auto polls = server.requests(3) - before;
  const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = cpu_now_us() - cpu0;
  {
    std::lock_guard lk(sink.m);
    sink.recording = false;
  }
  if (d.planned_reads() != 1) std::fprintf(stderr, "warning: %zu reads per round\n", d.planned_reads());
  d.stop();
  std::lock_guard lk(sink.m);

  auto r = summarize(sink.lat, polls, dt);
  r.cpu_us = polls ? cpu / double(polls) : 0;
  return r;
}

void row(const char* transport, const char* client, const Result& r, const std::string& note) {
  std::printf("%-10s %-7s %9.0f %8.1f %9.1f %8.1f   %s\n", transport, client, r.polls_per_s, r.p50_us, r.p99_us,
              r.cpu_us, note.c_str());
}

std::string ratio(const Result& d, const Result& b) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "throughput %.2fx bare, p50 latency %.2fx, cpu/poll %.2fx",
                d.polls_per_s / b.polls_per_s, d.p50_us / b.p50_us, d.cpu_us / b.cpu_us);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 2;
  int registers = 10;
  int rounds = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--registers")) registers = std::clamp(std::atoi(argv[i + 1]), 4, 125);
    else if (!std::strcmp(argv[i], "--rounds")) rounds = std::max(1, std::atoi(argv[i + 1]));
  }
  std::printf("bench_modbus: %d holding registers per poll; bare and driver passes of %.1f s alternate, %d rounds, "
              "median shown\n\n", registers, seconds, rounds);
  std::printf("%-10s %-7s %9s %8s %9s %8s\n", "transport", "client", "polls/s", "p50 us", "p99 us", "cpu us");

  {  // TCP
    auto server = TestServer::tcp();
    server->on_request(stamp);
    if (!server->start()) return 1;
    ModbusSettings s;
    s.bus = TcpBus{"127.0.0.1", server->port()};
    std::vector<Result> bares, drvs;
    for (int i = 0; i < rounds; ++i) {
      bares.push_back(bare_loop(modbus_new_tcp("127.0.0.1", server->port()), registers, seconds));
      drvs.push_back(through_driver(*server, s, registers, seconds));
    }
    const auto bare = median(bares), drv = median(drvs);
    row("tcp", "bare", bare, "");
    row("tcp", "driver", drv, ratio(drv, bare));
    // At a panel's pace the driver delivers each sample at once (no batching): latency here
    // is what a gauge sees.
    bares.clear();
    drvs.clear();
    for (int i = 0; i < rounds; ++i) {
      bares.push_back(bare_loop(modbus_new_tcp("127.0.0.1", server->port()), registers, seconds, 1000));
      drvs.push_back(through_driver(*server, s, registers, seconds, 1000));
    }
    const auto bare_k = median(bares), drv_k = median(drvs);
    row("tcp 1kHz", "bare", bare_k, "");
    row("tcp 1kHz", "driver", drv_k, ratio(drv_k, bare_k));
  }

  const auto dir = std::filesystem::temp_directory_path() / ("bench_modbus_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const int baud = 115200;
  const double char_us = 10.0 * 1e6 / baud;
  const int frame_chars = 8 + 5 + 2 * registers;
  const double wire_us = (frame_chars + 2 * 3.5) * char_us;
  for (int paced = 0; paced < 2; ++paced) {
    SocatPair line(dir.string());
    if (!line.start()) {
      std::fprintf(stderr, "socat failed\n");
      return 1;
    }
    auto server = TestServer::rtu(line.b(), baud, 1);
    server->on_request(stamp);
    if (paced) server->set_delay_us((long long)wire_us);
    if (!server->start()) return 1;
    const char* name = paced ? "rtu paced" : "rtu pty";
    ModbusSettings s;
    RtuBus bus;
    bus.port = line.a();
    bus.baud = baud;
    bus.parity = 'N';
    s.bus = bus;
    std::vector<Result> bares, drvs;
    for (int i = 0; i < rounds; ++i) {
      bares.push_back(bare_loop(modbus_new_rtu(line.a().c_str(), baud, 'N', 8, 1), registers, seconds));
      drvs.push_back(through_driver(*server, s, registers, seconds));
    }
    const auto bare = median(bares), drv = median(drvs);
    row(name, "bare", bare, paced ? "" : "(pty: no baud pacing, memory speed)");
    std::string note = ratio(drv, bare);
    if (paced) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "; %.1f%% of the line limit", 100.0 * drv.polls_per_s * wire_us / 1e6);
      note += buf;
    }
    row(name, "driver", drv, note);
    if (paced) {
      Result limit;
      limit.polls_per_s = 1e6 / wire_us;
      limit.p50_us = limit.p99_us = wire_us;
      limit.cpu_us = 0;
      char buf[160];
      std::snprintf(buf, sizeof buf, "%d chars/poll (8 + %d) + 7 chars of silence at %d baud, 10 bits/char",
                    frame_chars, 5 + 2 * registers, baud);
      row(name, "limit", limit, buf);
    }
    server->stop();
  }
  std::filesystem::remove_all(dir);
  return 0;
}
