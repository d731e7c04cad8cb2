// The real daemon speaking sd_notify to a socket this test owns, as systemd would see it:
// READY=1 once the panel runs, RELOADING=1 + MONOTONIC_USEC then READY=1 around SIGHUP,
// STOPPING=1 on SIGTERM, WATCHDOG=1 at half of WATCHDOG_USEC (no more pings once the loop
// stalls: tests/daemon/host/test_watchdog_stall.cpp). Runs build/bin/panelbridge on the demo panel.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "support/notify_socket.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;

class DaemonNotify : public ::testing::Test {
 protected:
  void SetUp() override {
    fd_ = pb::test::bind_notify_socket("pb-daemon-notify", dir_);
    ASSERT_GE(fd_, 0) << "no socket bound in " << dir_;
  }
  void TearDown() override {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(fd_);
    std::filesystem::remove_all(dir_);
  }

  // Starts `panelbridge run --config demo.yaml` with NOTIFY_SOCKET and `extra` in its
  // environment, stderr to a file.
  void start(std::vector<std::string> extra) {
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) {
      const std::string kv = *e;
      if (kv.rfind("NOTIFY_SOCKET=", 0) && kv.rfind("WATCHDOG_", 0) && kv.rfind("JOURNAL_STREAM=", 0) &&
          kv.rfind("PB_", 0))
        env.push_back(kv);
    }
    env.push_back("NOTIFY_SOCKET=" + dir_ + "/notify");
    for (auto& kv : extra) env.push_back(kv);
    std::vector<char*> envp;
    for (auto& kv : env) envp.push_back(kv.data());
    envp.push_back(nullptr);
    std::string exe = PB_BINARY_DIR "/bin/panelbridge";
    std::string run = "run", opt = "--config", cfg = PB_SOURCE_DIR "/config/examples/demo.yaml";
    char* argv[] = {exe.data(), run.data(), opt.data(), cfg.data(), nullptr};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, (dir_ + "/stderr").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ASSERT_EQ(posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv, envp.data()), 0) << exe;
    posix_spawn_file_actions_destroy(&fa);
  }

  // The next datagram, or nullopt after `wait` of silence.
  std::optional<std::string> receive(std::chrono::milliseconds wait) {
    timeval tv{static_cast<time_t>(wait.count() / 1000), static_cast<suseconds_t>(wait.count() % 1000 * 1000)};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    char buf[4096];
    const ssize_t n = recv(fd_, buf, sizeof buf, 0);
    if (n < 0) return std::nullopt;
    return std::string(buf, static_cast<std::size_t>(n));
  }

  // Skips STATUS= and WATCHDOG=1 (periodic) until a datagram starting with `prefix`.
  std::optional<std::string> expect(const std::string& prefix, std::chrono::milliseconds wait = 10s) {
    while (auto msg = receive(wait)) {
      if (msg->rfind(prefix, 0) == 0) return msg;
      if (msg->rfind("STATUS=", 0) != 0 && *msg != "WATCHDOG=1") {
        ADD_FAILURE() << "unexpected datagram while waiting for " << prefix << ": " << *msg;
        return std::nullopt;
      }
    }
    ADD_FAILURE() << "no " << prefix << " within " << wait.count() << " ms; stderr:\n" << stderr_text();
    return std::nullopt;
  }

  std::string stderr_text() const {
    std::ifstream in(dir_ + "/stderr");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  std::string dir_;
  int fd_ = -1;
  pid_t pid_ = -1;
};

TEST_F(DaemonNotify, ReadyReloadStopSequenceAndSyslogPrefixedStderr) {
  start({});
  ASSERT_TRUE(expect("READY=1"));
  ASSERT_EQ(kill(pid_, SIGHUP), 0);
  const auto reloading = expect("RELOADING=1");
  ASSERT_TRUE(reloading);
  EXPECT_NE(reloading->find("\nMONOTONIC_USEC="), std::string::npos) << *reloading;
  ASSERT_TRUE(expect("READY=1"));
  ASSERT_EQ(kill(pid_, SIGTERM), 0);
  ASSERT_TRUE(expect("STOPPING=1"));
  int status = 0;
  ASSERT_EQ(waitpid(pid_, &status, 0), pid_);
  pid_ = -1;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  // Off systemd (no JOURNAL_STREAM) every log line names the panel, and carries no syslog
  // "<N>" prefix (that is for journald's stream parser only) and no colour (not a terminal).
  std::istringstream lines(stderr_text());
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    EXPECT_EQ(line.rfind("[demo] ", 0), 0u) << line;
    EXPECT_EQ(line.find('\x1b'), std::string::npos) << line;
  }
  EXPECT_GT(count, 0);
  EXPECT_NE(stderr_text().find("[demo] panel demo running: "), std::string::npos) << stderr_text();
}

TEST_F(DaemonNotify, NoWatchdogPingsWithoutWatchdogUsec) {
  start({});
  ASSERT_TRUE(expect("READY=1"));
  // Two seconds of datagrams: STATUS= lines may come, WATCHDOG=1 must not.
  const auto until = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < until) {
    if (auto msg = receive(200ms)) {
      EXPECT_NE(*msg, "WATCHDOG=1");
    }
  }
}

TEST_F(DaemonNotify, WatchdogPingsComeEveryHalfOfWatchdogUsec) {
  // Pings every 0.5 s (half of WATCHDOG_USEC). That they come from the loop itself, and stop
  // when it stalls: tests/daemon/host/test_watchdog_stall.cpp.
  start({"WATCHDOG_USEC=1000000"});
  ASSERT_TRUE(expect("READY=1"));
  int pings = 0;
  const auto until = std::chrono::steady_clock::now() + 15s;
  while (pings < 4 && std::chrono::steady_clock::now() < until)
    if (auto msg = receive(2s); msg && *msg == "WATCHDOG=1") ++pings;
  EXPECT_GE(pings, 4);
}

}  // namespace
