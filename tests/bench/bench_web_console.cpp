// The web console's cost: CPU time of the daemon process (utime + stime from /proc/PID/stat)
// over a fixed run of the demo panel, without the console, with it and no client, with one
// WebSocket client and with 20 (each reading every push, at most 30 a second), all in the
// same run. Prints a table. build-rel/bin/bench_web_console [seconds]
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include "support/child_process.hpp"
#include "web_client.hpp"

namespace {

double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Result {
  double cpu = 0, seconds = 0;
  long messages = 0;
};

Result measure(const std::string& config, bool web, int clients, double seconds) {
  std::vector<std::string> args{pb::test::panelbridge_binary(), "run", "--config", config};
  if (web) {
    args.push_back("--web");
    args.push_back("127.0.0.1:0");
  }
  pb::test::ChildProcess child(args);
  std::uint16_t port = 0;
  static const std::regex re("web console on http://[^:]+:([0-9]+)/");
  for (int i = 0; i < 500; ++i) {
    std::smatch m;
    const auto err = child.err();
    if (err.find("running:") != std::string::npos && (!web || std::regex_search(err, m, re))) {
      if (web) port = static_cast<std::uint16_t>(std::stoi(m[1]));
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::atomic<bool> stop{false};
  std::atomic<long> messages{0};
  std::vector<std::thread> readers;
  for (int c = 0; c < clients; ++c)
    readers.emplace_back([&] {
      pb::test::WsClient ws;
      std::string err;
      if (!ws.connect(port, "/ws", {{"Origin", "http://127.0.0.1:" + std::to_string(port)}}, &err)) return;
      while (!stop && ws.read(5)) ++messages;
    });
  std::this_thread::sleep_for(std::chrono::seconds(1));  // start-up and connections out of the figure
  const long m0 = messages;
  const double c0 = cpu_seconds(child.pid());
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  Result r;
  r.cpu = cpu_seconds(child.pid()) - c0;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.messages = messages - m0;
  stop = true;
  child.signal(SIGTERM);
  child.wait();
  for (auto& t : readers) t.join();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 20;
  const std::string config = std::string(PB_SOURCE_DIR) + "/config/examples/demo.yaml";
  std::printf("demo panel, %.0f s per run; CPU of the daemon process (utime + stime)\n", seconds);
  std::printf("%-28s %10s %12s %14s %12s\n", "run", "CPU s", "% of a core", "vs no console", "pushes/s/client");
  const Result base = measure(config, false, 0, seconds);
  auto row = [&](const char* name, const Result& r, int clients) {
    const double pct = 100.0 * r.cpu / r.seconds;
    const double base_pct = 100.0 * base.cpu / base.seconds;
    std::printf("%-28s %10.3f %11.2f%% %+13.2f%% %12.1f\n", name, r.cpu, pct, pct - base_pct,
                clients ? static_cast<double>(r.messages) / r.seconds / clients : 0.0);
  };
  row("no console", base, 0);
  row("console, no client", measure(config, true, 0, seconds), 0);
  row("console, 1 client", measure(config, true, 1, seconds), 1);
  row("console, 20 clients", measure(config, true, 20, seconds), 20);
  return 0;
}
