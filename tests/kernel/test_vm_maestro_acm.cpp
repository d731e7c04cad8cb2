// Runs INSIDE the test VM: the Maestro driver on a real USB CDC-ACM port. dummy_hcd plus a
// configfs gadget with the ACM function make /dev/ttyACM0 (cdc_acm, as a Maestro's command port
// appears) and /dev/ttyGS0 (the gadget's end). The driver opens `port: /dev/ttyACM0`; the test
// reads on ttyGS0 exactly the bytes it wrote, answers its Get Position/Get Errors queries with
// bytes chosen here, and unplugs and replugs the gadget.
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <functional>
#include <variant>

#include "drivers/maestro/maestro_driver.hpp"
#include "maestro_gadgets.hpp"
#include "support/bytes_peer.hpp"
#include "support/driver_events.hpp"
#include "support/run_loop.hpp"

namespace pb::maestro {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;
using Bytes = std::vector<std::uint8_t>;

using Recorder = pb::test::LoggingRecorder;

int open_raw(const char* path) {
  const int fd = ::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return -1;
  termios t{};
  ::tcgetattr(fd, &t);
  ::cfmakeraw(&t);  // no echo: an echo would come back to the driver as an answer
  ::tcsetattr(fd, TCSANOW, &t);
  return fd;
}

struct Peer {
  boost::asio::io_context& loop;
  int gs = -1;
  test::BytesPeer bytes{loop, gs, 10ms, 10000ms};
  Bytes take(std::size_t n) { return bytes.take(n); }
  void answer(const Bytes& b) { ASSERT_EQ(::write(gs, b.data(), b.size()), ssize_t(b.size())); }
  bool run_until(const std::function<bool()>& done, std::chrono::milliseconds limit = 10000ms) {
    return test::run_loop_until(loop, done, limit, 10ms);
  }
};

ChannelId id(const drivers::BindResult& r) { return pb::test::bound_channel(r); }

TEST(MaestroOnAcmGadget, WritesExactBytesReadsAnswersAndFollowsUnplug) {
  pb::testing::AcmGadget gadget(0x1ffb, 0x008a, "00012345");
  ASSERT_TRUE(pb::testing::wait_for_path("/dev/ttyACM0", 100)) << "cdc_acm made no /dev/ttyACM0";
  ASSERT_TRUE(pb::testing::wait_for_path("/dev/ttyGS0", 100));
  boost::asio::io_context loop;
  Peer peer{loop, open_raw("/dev/ttyGS0")};
  ASSERT_GE(peer.gs, 0);

  MaestroSettings s;
  s.port = "/dev/ttyACM0";
  s.channels[0] = {20, 5};
  s.poll = 300ms;
  s.reconnect.first = 100ms;
  s.reconnect.max = 400ms;
  MaestroDriver drv("maestro", s);
  const auto servo0 = id(drv.bind_output("servo.0"));
  const auto pos0 = id(drv.bind_input("position.0"));
  const auto errors = id(drv.bind_input("errors"));
  Recorder rec;
  drv.write(servo0, 1500);  // before start: goes out right after the channel settings
  drv.start(loop, rec);
  ASSERT_EQ(drv.state(), DeviceState::online) << rec.reason;

  // Set Speed 20, Set Acceleration 5, Set Target 6000 (1500 us), then the poll's queries.
  EXPECT_EQ(peer.take(12), (Bytes{0x87, 0x00, 0x14, 0x00, 0x89, 0x00, 0x05, 0x00, 0x84, 0x00, 0x70, 0x2E}));
  EXPECT_EQ(peer.take(3), (Bytes{0x90, 0x00, 0xA1}));
  peer.answer({0x70, 0x17, 0x00, 0x00});  // position 6000, no errors
  ASSERT_TRUE(peer.run_until([&] { return rec.samples.size() >= 2; }));
  EXPECT_EQ(rec.samples[0], (std::pair<ChannelId, double>{pos0, 1500.0}));
  EXPECT_EQ(rec.samples[1], (std::pair<ChannelId, double>{errors, 0.0}));
  EXPECT_EQ(drv.state(), DeviceState::online);

  drv.write(servo0, 1000);
  drv.flush();
  EXPECT_EQ(peer.take(4), (Bytes{0x84, 0x00, 0x20, 0x1F}));
  EXPECT_EQ(peer.take(3), (Bytes{0x90, 0x00, 0xA1}));
  peer.answer({0xA0, 0x0F, 0x10, 0x00});  // position 4000 (low byte first), serial_protocol error
  ASSERT_TRUE(peer.run_until([&] { return drv.state() == DeviceState::degraded; }));
  EXPECT_EQ(rec.reason, "device 'maestro' (maestro): errors: serial_protocol");
  ASSERT_GE(rec.samples.size(), 4u);
  EXPECT_EQ(rec.samples[2], (std::pair<ChannelId, double>{pos0, 1000.0}));
  EXPECT_EQ(rec.samples[3], (std::pair<ChannelId, double>{errors, 16.0}));

  drv.release(servo0);
  EXPECT_EQ(peer.take(4), (Bytes{0x84, 0x00, 0x00, 0x00}));

  // Unplugged: the port vanishes, the driver goes offline naming it and retries.
  gadget.unplug();
  ASSERT_TRUE(peer.run_until([&] { return drv.state() == DeviceState::offline; })) << rec.reason;
  EXPECT_NE(rec.reason.find("port /dev/ttyACM0"), std::string::npos) << rec.reason;
  ::close(peer.gs);
  // Plugged again: reopened with backoff; the channel settings and the last target (0: off) again.
  gadget.plug();
  ASSERT_TRUE(pb::testing::wait_for_path("/dev/ttyGS0", 100));
  peer.gs = open_raw("/dev/ttyGS0");
  ASSERT_GE(peer.gs, 0);
  peer.bytes.got.clear();
  ASSERT_TRUE(peer.run_until([&] { return drv.state() != DeviceState::offline; }, 15000ms)) << rec.reason;
  EXPECT_EQ(peer.take(12), (Bytes{0x87, 0x00, 0x14, 0x00, 0x89, 0x00, 0x05, 0x00, 0x84, 0x00, 0x00, 0x00}));
  EXPECT_EQ(drv.counters().reconnects, 1u);
  drv.stop();
}

}  // namespace
}  // namespace pb::maestro
