// The Maestro driver on its serial link, against a pseudo-terminal: the test holds the pty's
// master side (what the Maestro would be), reads exactly what the driver wrote and answers its
// queries. A pty is a real tty (termios raw mode, non-blocking reads, EIO when the master closes),
// so nothing here is faked.
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>

#include <boost/asio/io_context.hpp>
#include <functional>
#include <variant>

#include "drivers/maestro/maestro_driver.hpp"
#include "support/pty.hpp"
#include "support/run_loop.hpp"
#include "support/bytes_peer.hpp"
#include "support/driver_events.hpp"

namespace pb::maestro {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;
using Bytes = std::vector<std::uint8_t>;

using Recorder = pb::test::DriverRecorder;

// The Maestro's side of the port.
struct Pty : test::Pty {
  void answer(const Bytes& b) const { ASSERT_EQ(::write(master, b.data(), b.size()), ssize_t(b.size())); }
};

struct MaestroSerialDriver : ::testing::Test {
  boost::asio::io_context loop;
  Pty pty;
  Recorder rec;
  test::BytesPeer peer{loop, pty.master, 5ms, 2000ms};  // the bytes the driver wrote, read from the master

  MaestroSettings settings(std::optional<std::uint8_t> device_number = {}, std::chrono::milliseconds poll = 50ms) {
    MaestroSettings s;
    s.port = pty.path;
    s.device_number = device_number;
    s.poll = poll;
    s.reconnect.first = 20ms;
    s.reconnect.max = 100ms;
    return s;
  }

  bool read_bytes(std::size_t n, std::chrono::milliseconds limit = 2000ms) { return peer.read_bytes(n, limit); }
  Bytes take(std::size_t n) { return peer.take(n); }
  bool run_until(const std::function<bool()>& done, std::chrono::milliseconds limit = 2000ms) {
    return test::run_loop_until(loop, done, limit, 5ms);
  }
};

ChannelId id(const drivers::BindResult& r) { return pb::test::bound_channel(r); }

TEST_F(MaestroSerialDriver, StartWritesSpeedAndAccelerationThenTargetsCoalescedPerLoopTurn) {
  auto s = settings({}, 60000ms);  // one poll, at start
  s.channels[0] = {20, 5};
  s.channels[3] = {std::nullopt, 7};
  MaestroDriver drv("maestro", s);
  const auto servo0 = id(drv.bind_output("servo.0"));
  const auto servo3 = id(drv.bind_output("servo.3"));
  drv.write(servo3, 1000);  // before start: kept, sent after the channel settings
  drv.start(loop, rec);
  EXPECT_EQ(drv.state(), DeviceState::online);
  EXPECT_EQ(take(16), (Bytes{0x87, 0, 20, 0, 0x89, 0, 5, 0, 0x89, 3, 7, 0, 0x84, 3, 0x20, 0x1F}));
  // The first poll: Get Position of the channel sent a pulse (does the Maestro still have it?),
  // Get Errors.
  EXPECT_EQ(take(3), (Bytes{0x90, 3, 0xA1}));
  pty.answer({0x20, 0x1F, 0, 0});
  // Three writes in one turn: the latest per channel goes out, both channels in one write.
  drv.write(servo0, 1000);
  drv.write(servo0, 1500);
  drv.write(servo3, 2000);
  EXPECT_FALSE(read_bytes(1, 50ms)) << "nothing before the change set ends";
  drv.flush();
  EXPECT_EQ(take(8), (Bytes{0x84, 0, 0x70, 0x2E, 0x84, 3, 0x40, 0x3E}));
  // The same value again sends nothing; release() sends target 0 (no pulses).
  drv.write(servo0, 1500);
  drv.flush();
  drv.release(servo0);
  EXPECT_EQ(take(4), (Bytes{0x84, 0, 0, 0}));
  drv.write(servo0, std::nan(""));
  drv.write(servo0, 5000);  // beyond 4095.75 us
  EXPECT_EQ(drv.counters().dropped, 2u);
  drv.stop();
}

TEST_F(MaestroSerialDriver, PololuProtocolWithDeviceNumber) {
  auto s = settings(12);
  s.channels[1] = {20, std::nullopt};
  MaestroDriver drv("maestro", s);
  const auto servo1 = id(drv.bind_output("servo.1"));
  drv.start(loop, rec);
  drv.write(servo1, 1500);
  drv.flush();
  EXPECT_EQ(take(12), (Bytes{0xAA, 12, 0x07, 1, 20, 0, 0xAA, 12, 0x04, 1, 0x70, 0x2E}));
  EXPECT_EQ(take(7), (Bytes{0xAA, 12, 0x10, 1, 0xAA, 12, 0x21}));  // the poll: channel 1's position, errors
  drv.stop();
}

TEST_F(MaestroSerialDriver, PollReadsPositionsAndErrorsAndErrorsDegrade) {
  MaestroDriver drv("maestro", settings());
  const auto pos2 = id(drv.bind_input("position.2"));
  const auto pos0 = id(drv.bind_input("position.0"));
  const auto errors = id(drv.bind_input("errors"));
  drv.start(loop, rec);
  EXPECT_EQ(take(5), (Bytes{0x90, 2, 0x90, 0, 0xA1}));
  pty.answer({0x70, 0x17, 0xA0, 0x0F, 0x00, 0x00});  // 6000, 4000, no errors
  ASSERT_TRUE(run_until([&] { return rec.samples.size() == 3; }));
  EXPECT_EQ(rec.samples[0], (std::pair<ChannelId, double>{pos2, 1500.0}));
  EXPECT_EQ(rec.samples[1], (std::pair<ChannelId, double>{pos0, 1000.0}));
  EXPECT_EQ(rec.samples[2], (std::pair<ChannelId, double>{errors, 0.0}));
  EXPECT_EQ(drv.state(), DeviceState::online);

  EXPECT_EQ(take(5), (Bytes{0x90, 2, 0x90, 0, 0xA1}));
  pty.answer({0x70, 0x17, 0xA0, 0x0F, 0x21, 0x00});  // unchanged positions; serial_signal + serial_timeout
  ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::degraded; }));
  EXPECT_EQ(rec.samples.size(), 4u);  // only errors changed
  EXPECT_EQ(rec.samples.back(), (std::pair<ChannelId, double>{errors, 33.0}));
  EXPECT_EQ(rec.last_reason(), "device 'maestro' (maestro): errors: serial_signal, serial_timeout");

  EXPECT_EQ(take(5), (Bytes{0x90, 2, 0x90, 0, 0xA1}));
  pty.answer({0x70, 0x17, 0xA0, 0x0F, 0x00, 0x00});  // Get Errors cleared them
  ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::online; }));
  drv.stop();
}

TEST_F(MaestroSerialDriver, NoAnswerInTimeDegradesAndTheNextAnswerRecovers) {
  MaestroDriver drv("maestro", settings());
  id(drv.bind_input("errors"));
  drv.start(loop, rec);
  EXPECT_EQ(take(1), (Bytes{0xA1}));
  pty.answer({0x00});  // half an answer
  ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::degraded; }, 1000ms));
  EXPECT_NE(rec.last_reason().find("no complete answer to Get Position/Get Errors within 250 ms (got 1 of 2 bytes)"),
            std::string::npos)
      << rec.last_reason();
  EXPECT_NE(rec.last_reason().find(pty.path), std::string::npos);
  peer.got.clear();
  EXPECT_EQ(take(1), (Bytes{0xA1}));
  pty.answer({0x00, 0x00});
  pty.answer({0x00, 0x00, 0x00});  // more than was asked: dropped, not taken for the next answer
  ASSERT_TRUE(run_until([&] { return drv.counters().dropped == 3; })) << drv.counters().dropped;
  ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::online; }));
  drv.stop();
}

TEST_F(MaestroSerialDriver, VanishedPortGoesOfflineNamingItAndRetries) {
  MaestroDriver drv("maestro", settings());
  const auto servo0 = id(drv.bind_output("servo.0"));
  drv.start(loop, rec);
  drv.write(servo0, 1500);
  drv.flush();
  EXPECT_EQ(take(7), (Bytes{0x84, 0, 0x70, 0x2E, 0x90, 0, 0xA1}));
  const auto path = pty.path;
  pty.hang_up();  // the pty's slave reads EIO, then its /dev/pts entry is gone
  ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::offline; }));
  EXPECT_NE(rec.last_reason().find("port " + path), std::string::npos) << rec.last_reason();
  // Reopening fails (the node is gone) and is retried: the reason names the port each time.
  ASSERT_TRUE(run_until([&] { return rec.last_reason().find("No such file") != std::string::npos ||
                                     rec.last_reason().find("Input/output") != std::string::npos; }));
  EXPECT_GE(drv.counters().errors, 1u);
  drv.stop();
}

// A Mini Maestro takes a change set as one Set Multiple Targets (0x9F count first targets...)
// per run of consecutive channels; a channel in the run that did not change gets its own
// target again. A lone changed channel is a plain Set Target.
TEST_F(MaestroSerialDriver, AMiniMaestroGetsAChangeSetAsOneSetMultipleTargets) {
  auto s = settings({}, 60000ms);
  s.model = model_by_name("mini12");
  ASSERT_TRUE(s.model);
  MaestroDriver drv("maestro", s);
  const auto a = id(drv.bind_output("servo.2")), b = id(drv.bind_output("servo.3")), c = id(drv.bind_output("servo.4"));
  const auto far = id(drv.bind_output("servo.9"));
  drv.start(loop, rec);
  EXPECT_EQ(take(1), (Bytes{0xA1}));
  pty.answer({0, 0});
  drv.write(a, 1000);
  drv.write(b, 1500);
  drv.write(c, 2000);
  drv.write(far, 1000);
  drv.flush();
  EXPECT_EQ(take(13), (Bytes{0x9F, 3, 2, 0x20, 0x1F, 0x70, 0x2E, 0x40, 0x3E, 0x84, 9, 0x20, 0x1F}));
  // 2 and 4 change, 3 does not: still one command (3 sent its own target again).
  drv.write(a, 1100);
  drv.write(c, 1900);
  drv.flush();
  EXPECT_EQ(take(9), (Bytes{0x9F, 3, 2, 0x30, 0x22, 0x70, 0x2E, 0x30, 0x3B}));
  EXPECT_FALSE(read_bytes(1, 50ms));
  drv.stop();
}

// A Micro Maestro (or one whose model is not given: it may be a Micro) has no Set Multiple
// Targets: one Set Target per changed channel, all in one write().
TEST_F(MaestroSerialDriver, AMicroMaestroGetsOneSetTargetPerChannel) {
  auto s = settings({}, 60000ms);
  s.model = model_by_name("micro6");
  MaestroDriver drv("maestro", s);
  const auto a = id(drv.bind_output("servo.0")), b = id(drv.bind_output("servo.1"));
  drv.start(loop, rec);
  EXPECT_EQ(take(1), (Bytes{0xA1}));
  drv.write(a, 1000);
  drv.write(b, 1500);
  drv.flush();
  EXPECT_EQ(take(8), (Bytes{0x84, 0, 0x20, 0x1F, 0x84, 1, 0x70, 0x2E}));
  drv.stop();
}

// Targets written while the port is gone are kept, the latest only, and sent on reopen: the
// Maestro never receives an older one after it.
TEST_F(MaestroSerialDriver, WhileAwayOnlyTheLatestTargetIsKeptAndSentOnReopen) {
  // The port by a link, as udev's /dev/serial/by-id names it: replugged, it points elsewhere.
  const std::string link = "/tmp/pb-maestro-" + std::to_string(::getpid());
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(pty.path.c_str(), link.c_str()), 0);
  auto s = settings({}, 60000ms);
  s.port = link;
  MaestroDriver drv("maestro", s);
  const auto servo0 = id(drv.bind_output("servo.0"));
  const auto errors = id(drv.bind_input("errors"));
  drv.start(loop, rec);
  EXPECT_EQ(take(1), (Bytes{0xA1}));
  pty.answer({0, 0});
  ASSERT_TRUE(run_until([&] { return rec.samples.size() == 1; }));
  drv.write(servo0, 1500);
  drv.flush();
  EXPECT_EQ(take(4), (Bytes{0x84, 0, 0x70, 0x2E}));
  pty.hang_up();
  ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::offline; }));
  for (double us : {1200.0, 1100.0, 1000.0}) {  // three turns while it is away
    drv.write(servo0, us);
    drv.flush();
  }
  Pty again;
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(again.path.c_str(), link.c_str()), 0);
  ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::online; }));
  Bytes replug;
  const auto end = std::chrono::steady_clock::now() + 2s;
  while (replug.size() < 7 && std::chrono::steady_clock::now() < end) {
    loop.restart();
    loop.run_for(5ms);
    std::uint8_t buf[64];
    for (ssize_t r; (r = ::read(again.master, buf, sizeof buf)) > 0;) replug.insert(replug.end(), buf, buf + r);
  }
  // 1000 us, then the poll (channel 0's position, errors): never 1200 or 1100.
  EXPECT_EQ(replug, (Bytes{0x84, 0, 0x20, 0x1F, 0x90, 0, 0xA1}));
  // The first answer after the reopen is delivered though nothing changed (errors still 0):
  // the daemon marks an input fresh only by a sample newer than the outage.
  ASSERT_EQ(::write(again.master, "\xA0\x0F\0\0", 4), 4);
  ASSERT_TRUE(run_until([&] { return rec.samples.size() == 2; }));
  EXPECT_EQ(rec.samples[1], (std::pair<ChannelId, double>{errors, 0.0}));
  drv.stop();
  ::unlink(link.c_str());
}

// A Maestro that restarts while its port stays open (a TTL serial link, its logic power dropping
// when the servos draw current) forgets every target and speed: its channels read 0, no pulses.
// A channel it had taken that reads 0 again gets the whole state sent again, once; a channel
// that never read back a position (an input channel, a Maestro that answers 0) never does.
TEST_F(MaestroSerialDriver, AMaestroThatRestartsWithThePortOpenIsSentItsSpeedsAndTargetsAgain) {
  auto s = settings({}, 50ms);
  s.channels[0] = {20, std::nullopt};
  MaestroDriver drv("maestro", s);
  const auto servo0 = id(drv.bind_output("servo.0")), servo1 = id(drv.bind_output("servo.1"));
  drv.start(loop, rec);
  drv.write(servo0, 1500);
  drv.write(servo1, 1000);
  drv.flush();
  EXPECT_EQ(take(12), (Bytes{0x87, 0, 20, 0, 0x84, 0, 0x70, 0x2E, 0x84, 1, 0x20, 0x1F}));
  EXPECT_EQ(take(5), (Bytes{0x90, 0, 0x90, 1, 0xA1}));
  pty.answer({0x70, 0x17, 0x20, 0x1F, 0, 0});  // 6000 (moving at its speed), 8000, no errors: taken
  // A new pulse for a channel taken: still taken (it moves toward it, never through 0).
  drv.write(servo0, 1600);
  drv.flush();
  EXPECT_EQ(take(4), (Bytes{0x84, 0, 0x00, 0x32}));
  EXPECT_EQ(take(5), (Bytes{0x90, 0, 0x90, 1, 0xA1}));
  EXPECT_TRUE(rec.faults.empty());
  pty.answer({0, 0, 0, 0, 0, 0});  // restarted: both off
  EXPECT_EQ(take(12), (Bytes{0x87, 0, 20, 0, 0x84, 0, 0x00, 0x32, 0x84, 1, 0x20, 0x1F}));
  ASSERT_EQ(rec.faults.size(), 1u);
  EXPECT_EQ(rec.faults[0], "device 'maestro' (maestro): servo.0 reads no pulses though it was sent 1600 us: the "
                           "Maestro restarted (is its logic power dropping when the servos draw current?) or went to "
                           "its on-error state; sending its speeds, accelerations and every target again");
  // Zeros again before it has taken them back: not judged (a Maestro that always answers 0,
  // or a channel set up as an input, is not sent its state on every poll).
  EXPECT_EQ(take(5), (Bytes{0x90, 0, 0x90, 1, 0xA1}));
  pty.answer({0, 0, 0, 0, 0, 0});
  EXPECT_EQ(take(5), (Bytes{0x90, 0, 0x90, 1, 0xA1})) << "the next poll, no resend";
  EXPECT_EQ(rec.faults.size(), 1u);
  // A released channel (target 0) is not read: off is what it was told.
  drv.release(servo1);
  pty.answer({0x70, 0x17, 0x20, 0x1F, 0, 0});
  EXPECT_EQ(take(4), (Bytes{0x84, 1, 0, 0}));
  EXPECT_EQ(take(3), (Bytes{0x90, 0, 0xA1}));
  drv.stop();
}

TEST_F(MaestroSerialDriver, MissingPortIsOfflineWithTheReason) {
  auto s = settings();
  s.port = "/dev/ttyNOPE9";
  MaestroDriver drv("maestro", s);
  drv.start(loop, rec);
  EXPECT_EQ(drv.state(), DeviceState::offline);
  EXPECT_EQ(rec.last_reason(), "device 'maestro' (maestro): port /dev/ttyNOPE9: No such file or directory");
  drv.stop();
}

TEST_F(MaestroSerialDriver, BindingNamesWhatIsValid) {
  auto s = settings();
  s.model = model_by_name("micro6");
  MaestroDriver drv("m", s);
  EXPECT_EQ(std::get<std::string>(drv.bind_output("servo.6")),
            "device 'm' (maestro) has no output channel 'servo.6'; outputs: servo.0 .. servo.5 (Micro Maestro 6)");
  EXPECT_EQ(std::get<std::string>(drv.bind_input("servo.0")),
            "device 'm' (maestro) has no input channel 'servo.0'; inputs: position.0 .. position.5, errors (Micro Maestro 6)");
  EXPECT_EQ(id(drv.bind_input("position.5")), id(drv.bind_input("position.5")));
  EXPECT_EQ(drv.channels().size(), 13u);
}

}  // namespace
}  // namespace pb::maestro
