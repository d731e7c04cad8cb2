// The watchdog's pings come from the host's own loop (sd_notify WATCHDOG=1 from a timer on it),
// so a stalled loop stops them and systemd restarts the instance. A PanelHost runs the demo
// panel in this process with NOTIFY_SOCKET pointing at a socket of the test's; the test blocks
// the loop with a handler of its own and sees the pings stop, and start again once it lets go.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <boost/asio/post.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <optional>
#include <thread>

#include "daemon/host/panel_host.hpp"

namespace pb::daemon {
namespace {

using namespace std::chrono_literals;

class NotifySocket {
 public:
  NotifySocket() {
    path_ = (std::filesystem::temp_directory_path() / ("pb-watchdog-" + std::to_string(::getpid()))).string();
    std::filesystem::remove(path_);
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    path_.copy(addr.sun_path, sizeof addr.sun_path - 1);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  }
  ~NotifySocket() {
    ::close(fd_);
    std::filesystem::remove(path_);
  }
  const std::string& path() const { return path_; }
  // The next datagram within `wait`, or nullopt.
  std::optional<std::string> receive(std::chrono::milliseconds wait) {
    timeval tv{static_cast<time_t>(wait.count() / 1000), static_cast<suseconds_t>(wait.count() % 1000 * 1000)};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    char buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n < 0) return std::nullopt;
    return std::string(buf, static_cast<std::size_t>(n));
  }
  // Counts WATCHDOG=1 until `silence` passes without one (true), or `limit` passes (false).
  bool pings_until_silent(std::chrono::milliseconds silence, std::chrono::seconds limit, int* pings) {
    const auto until = std::chrono::steady_clock::now() + limit;
    auto last = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() < until) {
      auto msg = receive(200ms);
      if (msg && *msg == "WATCHDOG=1") {
        ++*pings;
        last = std::chrono::steady_clock::now();
      } else if (std::chrono::steady_clock::now() - last >= silence) {
        return true;
      }
    }
    return false;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

TEST(WatchdogStall, PingsStopWhileTheLoopIsBlockedAndComeBackAfter) {
  NotifySocket sock;
  ::setenv("NOTIFY_SOCKET", sock.path().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "400000", 1);  // pings every 0.2 s
  ::unsetenv("WATCHDOG_PID");
  PanelHost::Options o;
  o.config = std::string(PB_SOURCE_DIR) + "/config/examples/demo.yaml";
  o.console = false;
  PanelHost host(o);
  std::thread runner([&] { host.run(); });
  int pings = 0;
  // Running: pings come (3 s limit for the first few on a loaded machine, 1 s of silence never).
  const auto until = std::chrono::steady_clock::now() + 30s;
  while (pings < 3 && std::chrono::steady_clock::now() < until)
    if (auto msg = sock.receive(1000ms); msg && *msg == "WATCHDOG=1") ++pings;
  EXPECT_GE(pings, 3) << "the loop pinged while it ran";

  std::promise<void> release;
  auto released = release.get_future().share();
  boost::asio::post(host.loop(), [released] { released.wait_for(60s); });  // the loop stalls here
  int during = 0;
  EXPECT_TRUE(sock.pings_until_silent(1500ms, 30s, &during)) << "WATCHDOG=1 kept coming from a blocked loop";
  release.set_value();
  int after = 0;
  const auto back = std::chrono::steady_clock::now() + 30s;
  while (after < 2 && std::chrono::steady_clock::now() < back)
    if (auto msg = sock.receive(1000ms); msg && *msg == "WATCHDOG=1") ++after;
  EXPECT_GE(after, 2) << "the loop pings again once it runs";

  boost::asio::post(host.loop(), [&] { host.request_stop("test"); });
  runner.join();
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
}

}  // namespace
}  // namespace pb::daemon
