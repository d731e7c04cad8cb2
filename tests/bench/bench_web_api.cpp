// A command's round trip, the Web API beside UDP (issue 24): the daemon's loop asks to begin a
// held command (WebApiLink::begin_command) and the stand-in Web API (tests/links/xplane/web,
// its own thread) marks it active; beside it, in the same run, the same loop fires a UDP CMND
// (XPlaneLink::send_command) and a bare socket on 127.0.0.1 receives it. Each is timed from the
// moment the request is posted to the loop to the moment the peer has it (the stand-in's own
// time stamp of the change; the receiving thread's clock after recv), on one steady clock.
// Not a test: machines here are noisy.
//
//   build/bin/bench_web_api [rounds]      (default 200)
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "fake_web_api.hpp"
#include "links/xplane/udp/xplane_link.hpp"
#include "links/xplane/web/web_api_link.hpp"

namespace {

using namespace pb::xplane;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::string kCommand = "sim/starters/engage_starter_1";

struct Quiet : web::WebApiListener, LinkListener {
  std::atomic<bool> connected{false};
  void on_link_state(bool c, std::string_view) override { connected = c; }
  void on_value(std::size_t, std::string_view, double) override {}
};

template <class F>
bool wait_for(F done, std::chrono::milliseconds timeout = 5s) {
  const auto until = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(20us);
  }
  return true;
}

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

void row(const char* what, const std::vector<double>& us) {
  std::printf("| %-48s | %6zu | %8.0f | %8.0f | %8.0f |\n", what, us.size(), pct(us, 0.5), pct(us, 0.99), pct(us, 1.0));
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 200;
  web::testing::FakeWebApi api;
  api.add_command(kCommand);

  // The bare "X-Plane" for UDP: a socket that stamps what it receives.
  const int udp = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  if (::bind(udp, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(udp, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    std::perror("bench_web_api: udp socket");
    return 1;
  }
  std::atomic<std::int64_t> udp_arrival{0};
  std::atomic<bool> quit{false};
  std::thread receiver([&] {
    char buf[512];
    timeval tv{0, 100000};
    ::setsockopt(udp, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    while (!quit)
      if (::recv(udp, buf, sizeof buf, 0) > 0) udp_arrival = Clock::now().time_since_epoch().count();
  });

  boost::asio::io_context loop;
  auto guard = boost::asio::make_work_guard(loop);
  Quiet listener;
  XPlaneConfig cfg;
  cfg.host = "127.0.0.1";
  cfg.port = ntohs(a.sin_port);
  XPlaneLink link(loop, cfg, listener);
  web::WebApiConfig wcfg{"127.0.0.1", api.port()};
  web::WebApiLink webl(loop, wcfg, {std::chrono::milliseconds(100), std::chrono::milliseconds(1000)}, listener);
  webl.set_commands({kCommand});
  boost::asio::post(loop, [&] {
    if (auto err = link.start()) std::fprintf(stderr, "bench_web_api: %s\n", err->c_str());
    webl.start();
  });
  std::thread loop_thread([&] { loop.run(); });
  if (!wait_for([&] { return listener.connected.load(); }) ||
      !wait_for([&] { return api.command_subscribers(kCommand) > 0 || api.request_count("commands") > 0; })) {
    std::fprintf(stderr, "bench_web_api: the stand-in Web API never connected\n");
    return 1;
  }
  std::this_thread::sleep_for(200ms);  // the look-ups answered

  std::vector<double> web_us, udp_us;
  for (int i = 0; i < rounds; ++i) {
    const auto before = api.command_changes().size();
    const auto t0 = Clock::now();
    boost::asio::post(loop, [&] {
      std::string why;
      if (!webl.begin_command(kCommand, &why)) std::fprintf(stderr, "bench_web_api: %s\n", why.c_str());
    });
    if (!wait_for([&] { return api.command_changes().size() > before; })) break;
    web_us.push_back(std::chrono::duration<double, std::micro>(api.command_changes().back().time - t0).count());
    boost::asio::post(loop, [&] { webl.end_command(kCommand); });
    if (!wait_for([&] { return !api.command_active(kCommand); })) break;

    udp_arrival = 0;
    const auto u0 = Clock::now();
    boost::asio::post(loop, [&] { link.send_command(kCommand); });
    if (!wait_for([&] { return udp_arrival.load() != 0; })) break;
    udp_us.push_back(std::chrono::duration<double, std::micro>(Clock::time_point(Clock::duration(udp_arrival.load())) - u0)
                         .count());
    std::this_thread::sleep_for(2ms);
  }
  boost::asio::post(loop, [&] {
    webl.stop();
    link.stop();
    guard.reset();
  });
  loop_thread.join();
  quit = true;
  receiver.join();
  ::close(udp);

  std::printf("A command's round trip: posted on the loop -> the peer has it (us), %d rounds\n\n", rounds);
  std::printf("| %-48s | %6s | %8s | %8s | %8s |\n", "path", "rounds", "p50", "p99", "max");
  std::printf("|%s|%s|%s|%s|%s|\n", std::string(50, '-').c_str(), std::string(8, '-').c_str(),
              std::string(10, '-').c_str(), std::string(10, '-').c_str(), std::string(10, '-').c_str());
  row("Web API: begin_command -> active at the stand-in", web_us);
  row("UDP: send_command (CMND) -> a bare socket", udp_us);
  return web_us.size() == static_cast<std::size_t>(rounds) && udp_us.size() == static_cast<std::size_t>(rounds) ? 0 : 1;
}
