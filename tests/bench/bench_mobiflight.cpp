// bench_mobiflight: the mobiflight family's serial path against a bare loop doing the same
// exchange on the same pty in the same run. The board is a small peer thread on the pty's master
// (answers the handshake like the firmware, counts commands, sends button events); it does the
// same work for both sides.
//   1. commands per second to one board: the driver with 16 output channels, every loop turn a
//      new value for each (coalesced per turn, one write per turn), against a loop that
//      write()s the same commands ("2,I,V;") to the same tty;
//   2. input event to dataref: the peer writes "7,Btn1,0;\r\n" / "7,Btn1,1;\r\n" every 2 ms;
//      through the driver and a PanelRuntime until the dataref reaches the sim link
//      (SimLink::write_dataref), against a loop that poll()s the tty, frames the line and
//      parses it. p50 and p99 from the peer's write() to that moment.
// usage: bench_mobiflight [seconds per measurement = 3]
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/panel_runtime.hpp"
#include "drivers/mobiflight/cmd_messenger.hpp"
#include "drivers/mobiflight/mobiflight_driver.hpp"

using namespace pb;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kOutputs = 16;
const char* kConfig = "1.22.Btn1:3.2.L0:3.3.L1:3.4.L2:3.5.L3:3.6.L4:3.7.L5:3.8.L6:3.9.L7:3.10.L8:3.11.L9:3.12.L10:3.13.L11:3.14.L12:3.15.L13:3.16.L14:3.17.L15:";

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

// The board: on the pty's master, in its own thread.
struct Peer {
  int master = -1;
  std::string slave;
  std::atomic<bool> run{true};
  std::atomic<std::uint64_t> commands{0};
  std::atomic<bool> send_events{false};
  std::mutex mutex;
  std::vector<Clock::time_point> sent;  // event k written at sent[k]
  std::thread thread;

  Peer() {
    int s = -1;
    char name[128];
    if (::openpty(&master, &s, name, nullptr, nullptr) != 0) std::abort();
    termios t{};
    ::tcgetattr(s, &t);
    ::cfmakeraw(&t);
    ::tcsetattr(s, TCSANOW, &t);
    ::close(s);
    slave = name;
    ::fcntl(master, F_SETFL, O_NONBLOCK);
    thread = std::thread([this] { loop(); });
  }
  ~Peer() {
    run = false;
    thread.join();
    ::close(master);
  }
  void reply(const std::string& s) { [[maybe_unused]] ssize_t n = ::write(master, s.data(), s.size()); }
  void loop() {
    mobiflight::Decoder d;
    bool pressed = false;
    auto next = Clock::now();
    while (run) {
      pollfd p{master, POLLIN, 0};
      ::poll(&p, 1, 1);
      std::uint8_t buf[4096];
      for (ssize_t n; (n = ::read(master, buf, sizeof buf)) > 0;)
        d.feed(std::span(buf, static_cast<std::size_t>(n)), [&](const mobiflight::Message& m) {
          if (m.id == 9) reply("10,MobiFlight Mega,Bench,SN-BEN-001,3.1.1,3.1.1;\r\n");
          else if (m.id == 12) reply(std::string("10,") + kConfig + ";\r\n");
          else if (m.id == 23) reply("7,Btn1,1;\r\n34;\r\n");
          else commands.fetch_add(1, std::memory_order_relaxed);
        });
      if (send_events && Clock::now() >= next) {
        next += std::chrono::milliseconds(2);
        pressed = !pressed;
        const auto t = Clock::now();
        reply(pressed ? "7,Btn1,0;\r\n" : "7,Btn1,1;\r\n");
        std::lock_guard lock(mutex);
        sent.push_back(t);
      }
    }
  }
};

struct Link final : daemon::SimLink {
  std::vector<Clock::time_point> got;
  void write_dataref(const std::string&, double) override { got.push_back(Clock::now()); }
  void send_command(const std::string&) override {}
};

std::string panel(const std::string& port) {
  std::string s = "panel: bench\ndevices:\n  mega: { driver: mobiflight, port: " + port + " }\n"
                  "inputs:\n  - { from: mega/button.Btn1, to: bench/btn, mode: momentary }\n";
  return s;
}

// 1a. commands per second through the driver.
double driver_rate(double seconds) {
  Peer peer;
  boost::asio::io_context loop;
  mobiflight::MobiFlightSettings s;
  s.port = peer.slave;
  s.keepalive = std::chrono::hours(1);
  mobiflight::MobiFlightDriver drv("mega", s);
  std::vector<drivers::ChannelId> ch;
  for (int i = 0; i < kOutputs; ++i) ch.push_back(std::get<drivers::ChannelId>(drv.bind_output("output.L" + std::to_string(i))));
  struct : drivers::DriverEvents {
    void on_sample(drivers::ChannelId, double, drivers::Clock::time_point) override {}
    void on_state(drivers::DeviceState, std::string_view) override {}
  } events;
  drv.start(loop, events);
  while (drv.state() != drivers::DeviceState::online) loop.run_one_for(std::chrono::milliseconds(10));
  const auto c0 = peer.commands.load();
  const auto t0 = Clock::now(), end = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  int k = 0;
  while (Clock::now() < end) {
    ++k;
    for (int i = 0; i < kOutputs; ++i) drv.write(ch[static_cast<std::size_t>(i)], (k + i) % 2 ? 1.0 : 0.0);
    loop.poll();  // one loop turn: the flush
  }
  // What the tty still holds arrives at the peer: count it in.
  const auto t1 = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  drv.stop();
  return static_cast<double>(peer.commands.load() - c0) / std::chrono::duration<double>(t1 - t0).count();
}

// 1b. the same commands from a bare write() loop.
double bare_rate(double seconds) {
  Peer peer;
  const int fd = ::open(peer.slave.c_str(), O_RDWR | O_NOCTTY);
  termios t{};
  ::tcgetattr(fd, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(fd, TCSANOW, &t);
  const auto c0 = peer.commands.load();
  const auto t0 = Clock::now(), end = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  std::string batch;
  int k = 0;
  while (Clock::now() < end) {
    ++k;
    batch.clear();
    for (int i = 0; i < kOutputs; ++i) batch += "2," + std::to_string(i) + "," + ((k + i) % 2 ? "255" : "0") + ";";
    [[maybe_unused]] ssize_t n = ::write(fd, batch.data(), batch.size());
  }
  const auto t1 = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::close(fd);
  return static_cast<double>(peer.commands.load() - c0) / std::chrono::duration<double>(t1 - t0).count();
}

std::vector<double> latencies(Peer& peer, const std::vector<Clock::time_point>& got) {
  std::lock_guard lock(peer.mutex);
  std::vector<double> out;
  for (std::size_t i = 0; i < got.size() && i < peer.sent.size(); ++i)
    out.push_back(std::chrono::duration<double, std::micro>(got[i] - peer.sent[i]).count());
  return out;
}

// 2a. event to dataref through the driver and the runtime.
std::vector<double> driver_latency(double seconds) {
  Peer peer;
  boost::asio::io_context loop;
  Diagnostics diags;
  auto cfg = config::load_panel_text(panel(peer.slave), "bench.yaml", diags);
  daemon::PanelRuntime::Options o;
  o.sim_link = false;
  auto rt = daemon::PanelRuntime::build(*cfg, loop, o, diags);
  if (!rt) {
    std::fprintf(stderr, "%s", diags.format().c_str());
    std::exit(1);
  }
  Link link;
  rt->set_sim_link(&link);
  rt->start();
  auto* drv = rt->device("mega");
  while (drv->state() != drivers::DeviceState::online) loop.run_one_for(std::chrono::milliseconds(10));
  loop.poll();
  link.got.clear();
  peer.send_events = true;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (Clock::now() < end) loop.run_one_for(std::chrono::milliseconds(5));
  peer.send_events = false;
  auto l = latencies(peer, link.got);
  rt->stop();
  return l;
}

// 2b. the same exchange, a bare poll/read/parse loop.
std::vector<double> bare_latency(double seconds) {
  Peer peer;
  const int fd = ::open(peer.slave.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  termios t{};
  ::tcgetattr(fd, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(fd, TCSANOW, &t);
  std::vector<Clock::time_point> got;
  std::string line;
  peer.send_events = true;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (Clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 5) <= 0) continue;
    char buf[512];
    for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;)
      for (ssize_t i = 0; i < n; ++i) {
        if (buf[i] != ';') {
          if (buf[i] != '\r' && buf[i] != '\n') line += buf[i];
          continue;
        }
        if (line.rfind("7,Btn1,", 0) == 0) {
          [[maybe_unused]] volatile int v = std::atoi(line.c_str() + 7);
          got.push_back(Clock::now());
        }
        line.clear();
      }
  }
  peer.send_events = false;
  ::close(fd);
  return latencies(peer, got);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  const double bare = bare_rate(seconds), driver = driver_rate(seconds);
  const auto bl = bare_latency(seconds), dl = driver_latency(seconds);
  std::printf("%-44s %14s %14s %8s\n", "what", "bare loop", "panelbridge", "ratio");
  std::printf("%-44s %14.0f %14.0f %8.2f\n", "commands per second to one board", bare, driver, driver / bare);
  std::printf("%-44s %14.1f %14.1f %8.2f\n", "event -> dataref p50 (us)", pct(bl, 0.5), pct(dl, 0.5), pct(dl, 0.5) / pct(bl, 0.5));
  std::printf("%-44s %14.1f %14.1f %8.2f\n", "event -> dataref p99 (us)", pct(bl, 0.99), pct(dl, 0.99), pct(dl, 0.99) / pct(bl, 0.99));
  std::printf("%-44s %14zu %14zu\n", "events measured", bl.size(), dl.size());
  return 0;
}
