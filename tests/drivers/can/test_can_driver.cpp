// The CAN driver in-process: a socketpair stands in for the raw socket (no kernel CAN stack).
#include "drivers/can/can_driver.hpp"

#include <gtest/gtest.h>

#include <bit>

#include "config/yaml_reader.hpp"
#include "tests/drivers/can/can_test_peer.hpp"
#include "support/settings_parse.hpp"

namespace pb::can {
namespace {

using namespace testing;
using drivers::DeviceState;

CanSettings settings(const std::string& yaml) {
  return test::accepted(yaml, "devices.ped", parse_can_settings);
}

const char* kPanel =
    "interface: vcan0\nreconnect: { first_ms: 10, max_ms: 20 }\n"
    "signals:\n"
    "  - { name: flaps, id: 0x120, start_bit: 0, length: 12, scale: 0.1 }\n"
    "  - { name: gear, id: 0x120, start_bit: 12, length: 1 }\n"
    "  - { name: qnh, id: 0x18FF0010, extended: true, start_bit: 7, length: 16, byte_order: motorola,\n"
    "      scale: 0.1, dlc: 2, direction: output }\n"
    "canaerospace: { node_id: 33 }\n";

struct Rig {
  PairOpener pairs;
  boost::asio::io_context loop;
  Recorder events;
  CanDriver driver;
  explicit Rig(const std::string& yaml = kPanel) : driver("ped", settings(yaml), pairs.opener()) {}
  drivers::ChannelId in(std::string_view name) {
    auto r = driver.bind_input(name);
    EXPECT_TRUE(std::holds_alternative<drivers::ChannelId>(r)) << std::get<std::string>(r);
    return std::get<drivers::ChannelId>(r);
  }
  drivers::ChannelId out(std::string_view name) {
    auto r = driver.bind_output(name);
    EXPECT_TRUE(std::holds_alternative<drivers::ChannelId>(r)) << std::get<std::string>(r);
    return std::get<drivers::ChannelId>(r);
  }
  int peer() const { return *pairs.peer; }
};

TEST(CanDriver, DeliversSignalsAndCanaerospaceValues) {
  Rig rig;
  const auto flaps = rig.in("flaps"), gear = rig.in("gear"), ias = rig.in("canaerospace.indicated_airspeed");
  rig.driver.start(rig.loop, rig.events);
  ASSERT_EQ(rig.driver.state(), DeviceState::online);
  send_frame(rig.peer(), 0x120, {0x96, 0x10, 0, 0, 0, 0, 0, 0});  // flaps raw 150, gear 1
  send_frame(rig.peer(), 315, {0x0A, 0x02, 0x00, 0x05, 0x42, 0xF1, 0x00, 0x00});
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.events.samples.size() >= 3; }));
  EXPECT_EQ(rig.events.samples[0].channel, flaps);
  EXPECT_DOUBLE_EQ(rig.events.samples[0].value, 15.0);
  EXPECT_EQ(rig.events.samples[1].channel, gear);
  EXPECT_DOUBLE_EQ(rig.events.samples[1].value, 1.0);
  EXPECT_EQ(rig.events.samples[2].channel, ias);
  EXPECT_DOUBLE_EQ(rig.events.samples[2].value, 120.5);
  EXPECT_EQ(rig.driver.counters().samples_in, 2u);
}

TEST(CanDriver, OnlyChangesAreDeliveredAfterTheFirst) {
  Rig rig;
  const auto flaps = rig.in("flaps");
  rig.driver.start(rig.loop, rig.events);
  send_frame(rig.peer(), 0x120, {0x96, 0, 0, 0, 0, 0, 0, 0});
  send_frame(rig.peer(), 0x120, {0x96, 0, 0, 0, 0, 0, 0, 0});
  send_frame(rig.peer(), 0x120, {0x97, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.counters().samples_in == 3; }));
  ASSERT_EQ(rig.events.samples.size(), 2u);
  EXPECT_EQ(rig.events.samples[1].channel, flaps);
  EXPECT_DOUBLE_EQ(rig.events.samples[1].value, 15.1);
}

TEST(CanDriver, WrongLengthsAndMalformedMessagesAreCountedAndDropped) {
  Rig rig;
  rig.in("flaps");
  rig.in("canaerospace.heading");
  rig.driver.start(rig.loop, rig.events);
  send_frame(rig.peer(), 0x120, {0x96, 0, 0, 0});                    // 4 bytes, frame has 8
  send_frame(rig.peer(), 321, {0x0A, 0x02, 0x00, 0x05, 0x43, 0x87});  // FLOAT in 6 bytes
  send_frame(rig.peer(), 0x121, {1, 2, 3, 4, 5, 6, 7, 8});            // nobody's id
  send_frame(rig.peer(), 0x120 | CAN_RTR_FLAG, {});                    // remote request
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.counters().dropped == 4; }));
  EXPECT_TRUE(rig.events.samples.empty());
  EXPECT_EQ(rig.driver.counters().samples_in, 0u);
}

TEST(CanDriver, OutputsAreSentByteExactOnChange) {
  Rig rig;
  const auto qnh = rig.out("qnh"), hdg = rig.out("canaerospace.heading");
  rig.driver.start(rig.loop, rig.events);
  rig.driver.write(qnh, 1013.2);  // raw 10132 = 0x2794, big-endian
  rig.driver.flush();
  auto f = receive_frame(rig.peer());
  ASSERT_TRUE(f);
  EXPECT_EQ(f->can_id, 0x18FF0010u | CAN_EFF_FLAG);
  EXPECT_EQ(payload(*f), (std::vector<std::uint8_t>{0x27, 0x94}));
  rig.driver.write(qnh, 1013.2);  // unchanged: not sent
  rig.driver.write(hdg, 270.0);
  rig.driver.flush();
  f = receive_frame(rig.peer());
  ASSERT_TRUE(f);
  EXPECT_EQ(f->can_id, 321u);
  EXPECT_EQ(payload(*f), (std::vector<std::uint8_t>{33, 0x02, 0x00, 0x00, 0x43, 0x87, 0x00, 0x00}));
  rig.driver.write(hdg, 90.0);  // 0x42B40000, message code 1
  rig.driver.flush();
  f = receive_frame(rig.peer());
  ASSERT_TRUE(f);
  EXPECT_EQ(payload(*f), (std::vector<std::uint8_t>{33, 0x02, 0x00, 0x01, 0x42, 0xB4, 0x00, 0x00}));
  EXPECT_EQ(rig.driver.counters().writes_out, 3u);
}

TEST(CanDriver, AReadBurstIsOneBatchAndAnErrorFrameKeepsItsPlace) {
  Rig rig;
  const auto flaps = rig.in("flaps"), gear = rig.in("gear");
  rig.driver.start(rig.loop, rig.events);
  const std::size_t states_before = rig.events.order.size();
  // Queued before the loop runs: one readable wake-up drains them all.
  send_frame(rig.peer(), 0x120, {0x96, 0x10, 0, 0, 0, 0, 0, 0});  // flaps 15.0, gear 1
  send_frame(rig.peer(), 0x120, {0x97, 0x10, 0, 0, 0, 0, 0, 0});  // flaps 15.1
  send_frame(rig.peer(), CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0});
  send_frame(rig.peer(), 0x120, {0x98, 0x00, 0, 0, 0, 0, 0, 0});  // flaps 15.2, gear 0
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.events.samples.size() >= 5; }));
  const std::vector<std::string> after(rig.events.order.begin() + std::ptrdiff_t(states_before), rig.events.order.end());
  EXPECT_EQ(after, (std::vector<std::string>{"samples 3", "state degraded", "samples 2"}));
  ASSERT_EQ(rig.events.samples.size(), 5u);
  EXPECT_EQ(rig.events.samples[2].channel, flaps);
  EXPECT_DOUBLE_EQ(rig.events.samples[2].value, 15.1);
  EXPECT_EQ(rig.events.samples[4].channel, gear);
  EXPECT_DOUBLE_EQ(rig.events.samples[4].value, 0.0);
}

TEST(CanDriver, ErrorFramesAreTheDeviceState) {
  Rig rig;
  rig.in("flaps");
  rig.driver.start(rig.loop, rig.events);
  send_frame(rig.peer(), CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::degraded; }));
  EXPECT_NE(rig.events.states.back().second.find("bus off"), std::string::npos);
  send_frame(rig.peer(), CAN_ERR_FLAG | CAN_ERR_RESTARTED, {0, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::online; }));
  send_frame(rig.peer(), CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_PASSIVE, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::degraded; }));
  send_frame(rig.peer(), CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_ACTIVE, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::online; }));
  EXPECT_EQ(rig.driver.counters().errors, 4u);
}

TEST(CanDriver, TimeoutMakesTheInputStaleOnceAndAFrameRefreshesIt) {
  // Only here a timeout: elsewhere a stale input would add samples on a loaded machine.
  std::string yaml = kPanel;
  yaml.replace(yaml.find("scale: 0.1 }"), 12, "scale: 0.1, timeout: 0.05 }");
  Rig rig(yaml);
  const auto flaps = rig.in("flaps");
  rig.driver.start(rig.loop, rig.events);
  send_frame(rig.peer(), 0x120, {0x96, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.events.samples.size() == 1; }));
  // Fresh after that sample, so one more stale must follow (a slow start may add an earlier one).
  const auto n = rig.events.stale.size();
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.events.stale.size() == n + 1; }));
  EXPECT_EQ(rig.events.stale.back(), flaps);
  send_frame(rig.peer(), 0x120, {0x96, 0, 0, 0, 0, 0, 0, 0});  // same value, delivered: it was stale
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.events.samples.size() == 2; }));
  EXPECT_DOUBLE_EQ(rig.events.samples[1].value, 15.0);
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.events.stale.size() == n + 2; }));
}

TEST(CanDriver, ReopensWithBackoffAndResendsOutputs) {
  Rig rig;
  const auto qnh = rig.out("qnh");
  rig.driver.start(rig.loop, rig.events);
  rig.driver.write(qnh, 1000.0);
  rig.driver.flush();
  ASSERT_TRUE(receive_frame(rig.peer()));
  *rig.pairs.fail = true;  // the interface stays down for the first reopen attempts
  ::close(*rig.pairs.peer);
  *rig.pairs.peer = -1;
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::offline; }));
  rig.driver.write(qnh, 1000.5);  // while offline: kept, the latest only
  rig.driver.flush();
  rig.driver.write(qnh, 1001.0);
  rig.driver.flush();
  *rig.pairs.fail = false;
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::online; }));
  EXPECT_EQ(*rig.pairs.opens, 2);
  EXPECT_EQ(rig.driver.counters().reconnects, 1u);
  auto f = receive_frame(rig.peer());
  ASSERT_TRUE(f);
  EXPECT_EQ(payload(*f), (std::vector<std::uint8_t>{0x27, 0x1A}));  // 10010
  EXPECT_FALSE(receive_frame(rig.peer(), 50));  // once: not the older value after it
}

TEST(CanDriver, UnknownChannelsSayWhatIsValid) {
  Rig rig;
  auto r = rig.driver.bind_input("flap");
  ASSERT_TRUE(std::holds_alternative<std::string>(r));
  EXPECT_EQ(std::get<std::string>(r),
            "device 'ped' (can) has no input channel 'flap'; inputs: flaps, gear, canaerospace.<name> (e.g. "
            "canaerospace.indicated_airspeed)");
  r = rig.driver.bind_input("qnh");
  EXPECT_NE(std::get<std::string>(r).find("declared as an output"), std::string::npos);
  r = rig.driver.bind_input("canaerospace.indicated_airsped");
  EXPECT_NE(std::get<std::string>(r).find("did you mean 'indicated_airspeed'"), std::string::npos) << std::get<std::string>(r);
}

const char* kFrames =
    "interface: vcan0\nreconnect: { first_ms: 10, max_ms: 20 }\n"
    "signals:\n"
    "  - { name: fuel, id: 0x200, start_bit: 0, length: 8, direction: output }\n"
    "  - { name: oil, id: 0x200, start_bit: 8, length: 8, direction: output }\n"
    "  - { name: spare, id: 0x200, start_bit: 16, length: 8, offset: 5, direction: output }\n"
    "  - { name: rpm, id: 0x201, start_bit: 0, length: 16, direction: output, dlc: 2 }\n"
    "  - { name: lamps, id: 0x202, start_bit: 0, length: 8, multiplexer: true, direction: output, dlc: 3 }\n"
    "  - { name: left, id: 0x202, start_bit: 8, length: 8, mux: 1, direction: output, dlc: 3 }\n"
    "  - { name: right, id: 0x202, start_bit: 8, length: 8, mux: 2, direction: output, dlc: 3 }\n"
    "  - { name: dim, id: 0x202, start_bit: 16, length: 8, direction: output, dlc: 3 }\n"
    "  - { name: flaps, id: 0x120, start_bit: 0, length: 12, scale: 0.1 }\n";

// Issue 13, point 1: a frame with several output signals went out with the unwritten ones at
// raw 0, and a complete frame 10-25 ms later. Now it waits for the last of its bound signals,
// and a change set is one frame per id.
TEST(CanDriver, AFrameGoesOutOnlyOnceEveryBoundOutputSignalHasAValue) {
  Rig rig(kFrames);
  const auto fuel = rig.out("fuel"), oil = rig.out("oil"), rpm = rig.out("rpm");
  rig.driver.start(rig.loop, rig.events);
  rig.driver.write(fuel, 7);
  rig.driver.write(rpm, 2400);
  rig.driver.flush();
  auto f = receive_frame(rig.peer());  // rpm's frame is complete; fuel's waits for oil
  ASSERT_TRUE(f);
  EXPECT_EQ(f->can_id, 0x201u);
  EXPECT_FALSE(receive_frame(rig.peer(), 50));
  rig.driver.write(oil, 9);
  rig.driver.flush();
  f = receive_frame(rig.peer());
  ASSERT_TRUE(f);
  EXPECT_EQ(f->can_id, 0x200u);
  // `spare` is bound by no output: raw 0 (its offset is the physical value a receiver sees).
  EXPECT_EQ(payload(*f), (std::vector<std::uint8_t>{7, 9, 0, 0, 0, 0, 0, 0}));
  // Both signals of one change set: one frame, never one per signal.
  rig.driver.write(fuel, 8);
  rig.driver.write(oil, 10);
  rig.driver.flush();
  f = receive_frame(rig.peer());
  ASSERT_TRUE(f);
  EXPECT_EQ(payload(*f), (std::vector<std::uint8_t>{8, 10, 0, 0, 0, 0, 0, 0}));
  EXPECT_FALSE(receive_frame(rig.peer(), 50));
  EXPECT_EQ(rig.driver.counters().writes_out, 3u);
}

TEST(CanDriver, NothingIsSentBeforeFlush) {
  Rig rig(kFrames);
  const auto rpm = rig.out("rpm");
  rig.driver.start(rig.loop, rig.events);
  rig.driver.write(rpm, 1);
  rig.driver.write(rpm, 2);
  EXPECT_FALSE(receive_frame(rig.peer(), 50));
  rig.driver.flush();
  auto f = receive_frame(rig.peer());
  ASSERT_TRUE(f);
  EXPECT_EQ(payload(*f), (std::vector<std::uint8_t>{2, 0}));  // the latest of the set
  EXPECT_FALSE(receive_frame(rig.peer(), 50));
}

// A multiplexed frame: one frame per page of the change set, each with the frame's other
// signals, the multiplexer set to the page.
TEST(CanDriver, AMultiplexedFrameGoesOutOncePerPageOfTheChangeSet) {
  Rig rig(kFrames);
  const auto left = rig.out("left"), right = rig.out("right"), dim = rig.out("dim");
  rig.driver.start(rig.loop, rig.events);
  rig.driver.write(left, 11);
  rig.driver.write(dim, 3);
  rig.driver.flush();
  auto f = receive_frame(rig.peer());  // page 1 is complete (left, dim); page 2 waits for right
  ASSERT_TRUE(f);
  EXPECT_EQ(payload(*f), (std::vector<std::uint8_t>{1, 11, 3}));
  EXPECT_FALSE(receive_frame(rig.peer(), 50));
  rig.driver.write(right, 22);
  rig.driver.write(dim, 4);  // on both pages
  rig.driver.flush();
  std::vector<std::vector<std::uint8_t>> got;
  for (int i = 0; i < 2; ++i)
    if (auto g = receive_frame(rig.peer())) got.push_back(payload(*g));
  EXPECT_EQ(got, (std::vector<std::vector<std::uint8_t>>{{1, 11, 4}, {2, 22, 4}}));
  EXPECT_FALSE(receive_frame(rig.peer(), 50));
}

// After a reopen every complete frame goes out once with its latest values; an incomplete one
// still waits.
TEST(CanDriver, AReopenSendsEachCompleteFrameOnceWithItsLatestValues) {
  Rig rig(kFrames);
  const auto fuel = rig.out("fuel"), rpm = rig.out("rpm");
  rig.out("oil");
  rig.driver.start(rig.loop, rig.events);
  rig.driver.write(rpm, 100);
  rig.driver.write(fuel, 1);
  rig.driver.flush();
  ASSERT_TRUE(receive_frame(rig.peer()));
  ::close(*rig.pairs.peer);
  *rig.pairs.peer = -1;
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::offline; }));
  for (double v : {200.0, 300.0}) {
    rig.driver.write(rpm, v);
    rig.driver.flush();
  }
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::online; }));
  auto f = receive_frame(rig.peer());
  ASSERT_TRUE(f);
  EXPECT_EQ(f->can_id, 0x201u);
  EXPECT_EQ(payload(*f), (std::vector<std::uint8_t>{0x2C, 0x01}));  // 300
  EXPECT_FALSE(receive_frame(rig.peer(), 50));                      // fuel's frame lacks oil
}

// After a reopen the first frame delivers every input it carries, unchanged ones too: the
// daemon marks the value fresh only by a sample newer than the outage.
TEST(CanDriver, TheFirstFrameAfterAReopenIsDeliveredEvenUnchanged) {
  Rig rig;
  const auto flaps = rig.in("flaps");
  rig.driver.start(rig.loop, rig.events);
  send_frame(rig.peer(), 0x120, {0x96, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.events.samples.size() == 1; }));
  ::close(*rig.pairs.peer);
  *rig.pairs.peer = -1;
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::offline; }));
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::online; }));
  send_frame(rig.peer(), 0x120, {0x96, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.events.samples.size() == 2; }));
  EXPECT_EQ(rig.events.samples[1].channel, flaps);
  EXPECT_DOUBLE_EQ(rig.events.samples[1].value, 15.0);
}

}  // namespace
}  // namespace pb::can
