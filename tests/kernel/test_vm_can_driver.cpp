// Runs INSIDE the test VM (tests/kernel/runvm.sh), against the real kernel CAN stack: a vcan0
// interface, the driver's raw socket with kernel filters, and a peer raw socket in this program
// that sends frames to the driver and receives what it writes.
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <thread>
#include <variant>

#include "config/yaml_reader.hpp"
#include "drivers/can/can_driver.hpp"
#include "support/run_loop.hpp"
#include "support/driver_events.hpp"

namespace pb::can {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;

struct Recorder : drivers::DriverEvents {
  std::vector<std::pair<ChannelId, double>> samples;
  std::atomic<std::size_t> count{0};
  std::vector<DeviceState> states;
  void on_sample(ChannelId c, double v, drivers::Clock::time_point) override {
    samples.emplace_back(c, v);
    ++count;
  }
  void on_state(DeviceState s, std::string_view) override { states.push_back(s); }
};

// Bounded so a broken kernel fails the test instead of hanging it.
bool run_until(boost::asio::io_context& loop, const std::function<bool()>& done, std::chrono::seconds limit = 60s) {
  return test::run_loop_until(loop, done, limit, 10ms);
}

void sh(const std::string& command) { ASSERT_EQ(std::system(command.c_str()), 0) << command; }

class VcanTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Room for the whole 10,000-frame burst in the driver's socket (see can_socket.cpp).
    std::ofstream("/proc/sys/net/core/rmem_max") << (32 << 20);
    std::system("ip link add dev vcan0 type vcan 2>/dev/null");
    ASSERT_EQ(std::system("ip link set vcan0 up"), 0);
  }

  void SetUp() override {
    peer_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    ASSERT_GE(peer_, 0);
    ifreq ifr{};
    std::strcpy(ifr.ifr_name, "vcan0");
    ASSERT_EQ(::ioctl(peer_, SIOCGIFINDEX, &ifr), 0);
    sockaddr_can a{};
    a.can_family = AF_CAN;
    a.can_ifindex = ifr.ifr_ifindex;
    ASSERT_EQ(::bind(peer_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  }
  void TearDown() override { ::close(peer_); }

  static CanSettings settings() {
    Diagnostics d;
    auto yaml = YAML::Load(
        "interface: vcan0\nreconnect: { first_ms: 20, max_ms: 100 }\n"
        "signals:\n"
        "  - { name: counter, id: 0x100, start_bit: 0, length: 16 }\n"
        "  - { name: qnh, id: 0x18FF0010, extended: true, start_bit: 7, length: 16, byte_order: motorola,\n"
        "      scale: 0.1, dlc: 2, direction: output }\n"
        "canaerospace: { node_id: 33 }\n");
    config::MapReader r(yaml, "vm.yaml", d, "devices.can");
    auto s = parse_can_settings(r);
    EXPECT_TRUE(s) << d.format();
    return *s;
  }

  void send(std::uint32_t id, std::vector<std::uint8_t> data) {
    can_frame f{};
    f.can_id = id;
    f.len = static_cast<std::uint8_t>(data.size());
    if (!data.empty()) std::memcpy(f.data, data.data(), data.size());
    while (::write(peer_, &f, sizeof f) != static_cast<ssize_t>(sizeof f)) {
      ASSERT_EQ(errno, ENOBUFS) << std::strerror(errno);  // tx queue full: wait, never drop
      std::this_thread::sleep_for(1ms);
    }
  }

  // The peer's socket, too, reports ENETDOWN once after `ip link set down`: read past it.
  std::optional<can_frame> receive(int wait_ms = 20000) {
    for (int tries = 0; tries < 4; ++tries) {
      pollfd p{peer_, POLLIN, 0};
      if (::poll(&p, 1, wait_ms) != 1) return std::nullopt;
      can_frame f{};
      const auto n = ::read(peer_, &f, sizeof f);
      if (n == static_cast<ssize_t>(sizeof f)) return f;
      if (n < 0 && errno == ENETDOWN) continue;
      return std::nullopt;
    }
    return std::nullopt;
  }

  int peer_ = -1;
  boost::asio::io_context loop_;
  Recorder events_;
};

ChannelId id(const drivers::BindResult& r) { return pb::test::bound_channel(r); }

TEST_F(VcanTest, ValuesArriveAndForeignIdsAreFilteredInTheKernel) {
  CanDriver d("can", settings());
  const auto counter = id(d.bind_input("counter"));
  const auto ias = id(d.bind_input("canaerospace.indicated_airspeed"));
  d.start(loop_, events_);
  ASSERT_EQ(d.state(), DeviceState::online);
  send(0x555, {1, 2, 3, 4, 5, 6, 7, 8});  // no filter for it: never reaches the driver
  send(0x100, {0x34, 0x12, 0, 0, 0, 0, 0, 0});
  send(315, {0x0A, 0x02, 0x00, 0x05, 0x42, 0xF1, 0x00, 0x00});
  ASSERT_TRUE(run_until(loop_, [&] { return events_.samples.size() >= 2; }));
  EXPECT_EQ(events_.samples[0], (std::pair<ChannelId, double>{counter, 0x1234}));
  EXPECT_EQ(events_.samples[1], (std::pair<ChannelId, double>{ias, 120.5}));
  EXPECT_EQ(d.counters().dropped, 0u);
  d.stop();
}

TEST_F(VcanTest, OutputsAreReceivedByteExact) {
  CanDriver d("can", settings());
  const auto qnh = id(d.bind_output("qnh"));
  const auto hdg = id(d.bind_output("canaerospace.heading"));
  d.start(loop_, events_);
  d.write(qnh, 1013.2);
  d.flush();
  auto f = receive();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->can_id, 0x18FF0010u | CAN_EFF_FLAG);
  ASSERT_EQ(f->len, 2);
  EXPECT_EQ(f->data[0], 0x27);
  EXPECT_EQ(f->data[1], 0x94);
  d.write(hdg, 270.0);
  d.flush();
  f = receive();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->can_id, 321u);
  const std::vector<std::uint8_t> expect = {33, 0x02, 0x00, 0x00, 0x43, 0x87, 0x00, 0x00};
  EXPECT_EQ(std::vector<std::uint8_t>(f->data, f->data + f->len), expect);
  d.stop();
}

TEST_F(VcanTest, ABurstOf10000FramesLosesNone) {
  CanDriver d("can", settings());
  const auto counter = id(d.bind_input("counter"));
  d.start(loop_, events_);
  ASSERT_EQ(d.state(), DeviceState::online);
  std::thread sender([&] {
    for (std::uint32_t i = 1; i <= 10000; ++i)
      send(0x100, {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8), 0, 0, 0, 0, 0, 0});
  });
  const bool all = run_until(loop_, [&] { return events_.count == 10000; }, 120s);
  sender.join();
  ASSERT_TRUE(all) << "received " << events_.count << " of 10000";
  for (std::size_t i = 0; i < events_.samples.size(); ++i) {
    ASSERT_EQ(events_.samples[i].first, counter);
    ASSERT_EQ(events_.samples[i].second, static_cast<double>(i + 1)) << "at " << i;
  }
  EXPECT_EQ(d.counters().samples_in, 10000u);
  EXPECT_EQ(d.counters().dropped, 0u);
  d.stop();
}

TEST_F(VcanTest, InterfaceDownAndUpIsSurvived) {
  CanDriver d("can", settings());
  id(d.bind_input("counter"));
  const auto qnh = id(d.bind_output("qnh"));
  d.start(loop_, events_);
  d.write(qnh, 1000.0);
  d.flush();
  ASSERT_TRUE(receive());
  sh("ip link set vcan0 down");
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::offline; }));
  d.write(qnh, 1001.0);  // kept while offline
  d.flush();
  sh("ip link set vcan0 up");
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::online; }));
  EXPECT_GE(d.counters().reconnects, 1u);
  auto f = receive();  // the kept output, re-sent on reopen
  ASSERT_TRUE(f);
  EXPECT_EQ(f->data[0], 0x27);
  EXPECT_EQ(f->data[1], 0x1A);
  send(0x100, {0x07, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(run_until(loop_, [&] { return !events_.samples.empty() && events_.samples.back().second == 7; }));
  d.stop();
}

}  // namespace
}  // namespace pb::can
