// drivers/tty_stream against a real pty (tests/support/pty.hpp) standing for the USB serial device.
#include "drivers/common/tty_stream.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "support/pty.hpp"
#include "support/run_loop.hpp"

namespace pb::drivers {
namespace {

using namespace std::chrono_literals;

using test::Pty;

struct TtyStreamTest : ::testing::Test {
  boost::asio::io_context loop;
  Pty pty;
  bool until(const std::function<bool()>& done) { return test::run_loop_until(loop, done, 5s, 5ms); }
  // The stream opened, or a failure saying why not.
  static ::testing::AssertionResult opened(TtyStream& tty) {
    std::string why;
    if (tty.open(why)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << why;
  }
  // Writes numbered lines until the tty takes no more (the master reads nothing meanwhile):
  // the last ones wait in the stream's outbox. Returns every byte written.
  static std::string fill(TtyStream& tty) {
    std::string sent;
    for (int i = 0; tty.queued() == 0 && i < 100000; ++i) {
      const std::string line = std::to_string(i) + ",";
      sent += line;
      tty.write(line);
    }
    return sent;
  }
};

TEST_F(TtyStreamTest, BytesGoOutAndComeInRaw) {
  TtyStream tty(loop, pty.path);
  ASSERT_TRUE(opened(tty));
  std::string in;
  tty.on_bytes = [&](std::span<const std::uint8_t> b) { in.append(reinterpret_cast<const char*>(b.data()), b.size()); };
  // Raw: a CR, a LF, a ^C and a 0xFF pass unchanged both ways (no echo, no translation).
  const std::string bytes("1,OK;\r\n\x03\xff", 9);
  tty.write(bytes);
  std::string out;
  ASSERT_TRUE(until([&] { return (out += pty.read_all()).size() >= bytes.size(); }));
  EXPECT_EQ(out, bytes);
  ASSERT_EQ(::write(pty.master, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  ASSERT_TRUE(until([&] { return in.size() >= bytes.size(); }));
  EXPECT_EQ(in, bytes);
  EXPECT_EQ(tty.queued(), 0u);
}

TEST_F(TtyStreamTest, AMissingPortSaysWhichAndWhy) {
  TtyStream tty(loop, "/dev/ttyNOPE9");
  std::string why;
  EXPECT_FALSE(tty.open(why));
  EXPECT_EQ(why, "port /dev/ttyNOPE9: No such file or directory");
  EXPECT_FALSE(tty.is_open());
}

TEST_F(TtyStreamTest, AFileThatIsNoTtyIsRefused) {
  TtyStream tty(loop, "/dev/null");
  std::string why;
  EXPECT_FALSE(tty.open(why));
  EXPECT_EQ(why.rfind("port /dev/null: not a serial port: ", 0), 0u) << why;
}

TEST_F(TtyStreamTest, AnExclusivePortHeldByAnotherProgramIsLeftAlone) {
  const int other = ::open(pty.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(other, 0);
  ASSERT_EQ(::flock(other, LOCK_EX | LOCK_NB), 0);
  TtyStream tty(loop, pty.path, {.exclusive = true});
  std::string why;
  EXPECT_FALSE(tty.open(why));
  EXPECT_EQ(why, "port " + pty.path + ": in use by another program (it holds the port's lock)");
  TtyStream shared(loop, pty.path);  // not exclusive: opens beside it
  EXPECT_TRUE(shared.open(why)) << why;
  ::close(other);
  EXPECT_TRUE(tty.open(why)) << why;
}

TEST_F(TtyStreamTest, HangupOnCloseIsSetOnlyWhenAsked) {
  for (bool hupcl : {false, true}) {
    TtyStream tty(loop, pty.path, {.hangup_on_close = hupcl});
    ASSERT_TRUE(opened(tty));
    const int probe = ::open(pty.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    ASSERT_GE(probe, 0);
    termios t{};
    ASSERT_EQ(::tcgetattr(probe, &t), 0);
    EXPECT_EQ((t.c_cflag & HUPCL) != 0, hupcl);
    EXPECT_EQ(t.c_cflag & CRTSCTS, 0u);
    EXPECT_EQ(t.c_lflag & (ICANON | ECHO), 0u);
    ::close(probe);
  }
}

TEST_F(TtyStreamTest, ADeviceThatGoesAwayIsLostOnceAndClosed) {
  TtyStream tty(loop, pty.path);
  ASSERT_TRUE(opened(tty));
  int lost = 0;
  std::string said;
  tty.on_lost = [&](const std::string& w) {
    ++lost;
    said = w;
  };
  pty.hang_up();
  ASSERT_TRUE(until([&] { return lost > 0; }));
  loop.restart();
  loop.run_for(50ms);
  EXPECT_EQ(lost, 1);
  EXPECT_FALSE(tty.is_open());
  EXPECT_EQ(said.rfind("port " + pty.path + ": ", 0), 0u) << said;
  tty.write("nothing: the port is closed");  // ignored, no second on_lost
  EXPECT_EQ(tty.queued(), 0u);
  EXPECT_EQ(lost, 1);
}

// A device that stops reading: the tty fills, the rest waits in the outbox, and goes (with
// on_drained) once the device reads again; nothing is lost or reordered.
TEST_F(TtyStreamTest, WhatAFullTtyCannotTakeWaitsAndGoesInOrder) {
  TtyStream tty(loop, pty.path);
  ASSERT_TRUE(opened(tty));
  int drained = 0;
  tty.on_drained = [&] { ++drained; };
  std::string sent = fill(tty);
  ASSERT_GT(tty.queued(), 0u) << "the pty never filled";
  for (int i = 0; i < 50; ++i) tty.write("x");  // behind the full tty, in order
  sent += std::string(50, 'x');
  EXPECT_EQ(drained, 0);
  std::string got;
  ASSERT_TRUE(until([&] {
    got += pty.read_all();
    return got.size() >= sent.size();
  }));
  EXPECT_EQ(got, sent);
  EXPECT_EQ(tty.queued(), 0u);
  EXPECT_EQ(drained, 1);
}

TEST_F(TtyStreamTest, CloseGivesQueuedBytesTheirTimeToLeave) {
  TtyStream tty(loop, pty.path);
  ASSERT_TRUE(opened(tty));
  const std::string sent = fill(tty);  // the park values, the last of them still queued
  ASSERT_GT(tty.queued(), 0u) << "the pty never filled";
  // The device reads while close() waits: close takes what is queued to the tty.
  std::string got;
  std::thread reader([&] {
    const auto end = std::chrono::steady_clock::now() + 3s;
    while (got.size() < sent.size() && std::chrono::steady_clock::now() < end) {
      got += pty.read_all();
      std::this_thread::sleep_for(1ms);
    }
  });
  tty.close(2000ms);
  reader.join();
  EXPECT_FALSE(tty.is_open());
  EXPECT_EQ(got, sent);
}

TEST_F(TtyStreamTest, InputBeforeOpenAndDiscardedInputAreNotDelivered) {
  ASSERT_EQ(::write(pty.master, "old;", 4), 4);  // said to nobody before the open
  TtyStream tty(loop, pty.path);
  ASSERT_TRUE(opened(tty));
  std::string in;
  tty.on_bytes = [&](std::span<const std::uint8_t> b) { in.append(reinterpret_cast<const char*>(b.data()), b.size()); };
  ASSERT_EQ(::write(pty.master, "late;", 5), 5);
  std::this_thread::sleep_for(20ms);  // in the tty, not read yet (the loop has not run)
  tty.discard_input();
  ASSERT_EQ(::write(pty.master, "new;", 4), 4);
  ASSERT_TRUE(until([&] { return in.size() >= 4; }));
  loop.restart();
  loop.run_for(20ms);
  EXPECT_EQ(in, "new;");
}

TEST_F(TtyStreamTest, ACallbackMayDestroyTheStream) {
  auto tty = std::make_unique<TtyStream>(loop, pty.path);
  ASSERT_TRUE(opened(*tty));
  int calls = 0;
  tty->on_bytes = [&](std::span<const std::uint8_t>) {
    ++calls;
    tty.reset();
  };
  ASSERT_EQ(::write(pty.master, "a;b;c;", 6), 6);
  ASSERT_TRUE(until([&] { return calls > 0; }));
  loop.restart();
  loop.run_for(20ms);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(tty, nullptr);
}

}  // namespace
}  // namespace pb::drivers
