// Notifier speaks the sd_notify(3) datagram protocol: each call is exactly one datagram with the
// documented assignment(s), and nothing at all is sent when NOTIFY_SOCKET is unset.
#include "daemon/service/sd_notify.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "support/notify_socket.hpp"

namespace {

std::uint64_t now_usec() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000u +
         static_cast<std::uint64_t>(ts.tv_nsec) / 1'000u;
}

// Plays the service manager: a bound datagram socket whose path goes into NOTIFY_SOCKET.
class NotifySocket : public ::testing::Test {
 protected:
  void SetUp() override {
    fd_ = pb::test::bind_notify_socket("pb-notify", dir_);
    ASSERT_GE(fd_, 0) << "no socket bound in " << dir_;
    path_ = dir_ + "/notify";
    // A missing datagram must fail the test, not hang it.
    timeval tv{2, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    setenv("NOTIFY_SOCKET", path_.c_str(), 1);
  }
  void TearDown() override {
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
    if (fd_ >= 0) close(fd_);
    std::filesystem::remove_all(dir_);
  }
  std::optional<std::string> receive(int flags = 0) {
    char buf[4096];
    const ssize_t n = recv(fd_, buf, sizeof buf, flags);
    if (n < 0) return std::nullopt;
    return std::string(buf, static_cast<std::size_t>(n));
  }

  std::string dir_, path_;
  int fd_ = -1;
  pb::daemon::Notifier notifier_;
};

TEST_F(NotifySocket, ReadySendsReady1) {
  EXPECT_TRUE(notifier_.ready());
  EXPECT_EQ(receive(), "READY=1");
}

TEST_F(NotifySocket, StatusSendsOneStatusLine) {
  EXPECT_TRUE(notifier_.status("3 devices online, link up"));
  EXPECT_EQ(receive(), "STATUS=3 devices online, link up");
}

TEST_F(NotifySocket, StatusNewlineCannotInjectAnotherAssignment) {
  EXPECT_TRUE(notifier_.status("bad\nREADY=1"));
  EXPECT_EQ(receive(), "STATUS=bad READY=1");
}

TEST_F(NotifySocket, ReloadingSendsMonotonicTimestampOfNow) {
  const std::uint64_t before = now_usec();
  EXPECT_TRUE(notifier_.reloading());
  const std::uint64_t after = now_usec();
  const auto msg = receive();
  ASSERT_TRUE(msg);
  const std::string prefix = "RELOADING=1\nMONOTONIC_USEC=";
  ASSERT_EQ(msg->substr(0, prefix.size()), prefix) << *msg;
  const std::string digits = msg->substr(prefix.size());
  ASSERT_FALSE(digits.empty());
  ASSERT_EQ(digits.find_first_not_of("0123456789"), std::string::npos) << *msg;
  const std::uint64_t stamp = std::stoull(digits);
  EXPECT_GE(stamp, before);
  EXPECT_LE(stamp, after);
}

TEST_F(NotifySocket, StoppingSendsStopping1) {
  EXPECT_TRUE(notifier_.stopping());
  EXPECT_EQ(receive(), "STOPPING=1");
}

TEST_F(NotifySocket, WatchdogPingSendsWatchdog1) {
  EXPECT_TRUE(notifier_.watchdog_ping());
  EXPECT_EQ(receive(), "WATCHDOG=1");
}

TEST_F(NotifySocket, CallsAreSeparateDatagramsInOrder) {
  notifier_.ready();
  notifier_.watchdog_ping();
  notifier_.stopping();
  EXPECT_EQ(receive(), "READY=1");
  EXPECT_EQ(receive(), "WATCHDOG=1");
  EXPECT_EQ(receive(), "STOPPING=1");
}

TEST_F(NotifySocket, WithoutNotifySocketNothingIsSent) {
  unsetenv("NOTIFY_SOCKET");
  EXPECT_FALSE(notifier_.ready());
  EXPECT_FALSE(notifier_.watchdog_ping());
  EXPECT_FALSE(notifier_.status("x"));
  EXPECT_EQ(receive(MSG_DONTWAIT), std::nullopt);
}

TEST_F(NotifySocket, WatchdogIntervalIsHalfOfWatchdogUsec) {
  setenv("WATCHDOG_USEC", "3000000", 1);
  setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
  EXPECT_EQ(notifier_.watchdog_interval(), std::chrono::microseconds(1'500'000));
}

TEST_F(NotifySocket, WatchdogIntervalWithoutPidStillApplies) {
  // WATCHDOG_PID is optional in the protocol: absent means "this process".
  setenv("WATCHDOG_USEC", "20000000", 1);
  EXPECT_EQ(notifier_.watchdog_interval(), std::chrono::microseconds(10'000'000));
}

TEST_F(NotifySocket, WatchdogIntervalForAnotherPidIsNone) {
  setenv("WATCHDOG_USEC", "3000000", 1);
  setenv("WATCHDOG_PID", std::to_string(getpid() + 1).c_str(), 1);
  EXPECT_EQ(notifier_.watchdog_interval(), std::nullopt);
}

TEST_F(NotifySocket, WatchdogIntervalUnsetIsNone) {
  EXPECT_EQ(notifier_.watchdog_interval(), std::nullopt);
}

}  // namespace
