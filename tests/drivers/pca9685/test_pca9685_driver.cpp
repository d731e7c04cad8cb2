// The PCA9685 driver in-process, against a fake chip (tests/drivers/pca9685/fake_pca9685.hpp): init,
// coalesced flushes, release, refused pulses, offline and reconnect, stop.
#include "drivers/pca9685/pca9685_driver.hpp"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <cmath>
#include <functional>

#include "config/yaml_reader.hpp"
#include "tests/drivers/pca9685/fake_pca9685.hpp"
#include "support/run_loop.hpp"
#include "support/settings_parse.hpp"

namespace pb::i2c {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;

Pca9685Settings settings(const std::string& extra = "") {
  return test::accepted("bus: /dev/i2c-7\naddress: 0x40\nreconnect: { first_ms: 10, max_ms: 40 }\n" + extra,
                        "devices.servos", parse_pca9685_settings);
}

struct Events : drivers::DriverEvents {
  std::vector<std::pair<DeviceState, std::string>> states;
  void on_sample(ChannelId, double, drivers::Clock::time_point) override {}
  void on_state(DeviceState s, std::string_view why) override { states.emplace_back(s, std::string(why)); }
};

bool run_until(boost::asio::io_context& loop, const std::function<bool()>& done, std::chrono::milliseconds limit = 5000ms) {
  return test::run_loop_until(loop, done, limit, 1ms);
}

struct Rig {
  FakePca9685 chip;
  boost::asio::io_context loop;
  Events events;
  Pca9685Driver driver;
  explicit Rig(const std::string& extra = "") : driver("servos", settings(extra), chip.opener()) {}
  ChannelId out(std::string_view name) {
    auto r = driver.bind_output(name);
    EXPECT_TRUE(std::holds_alternative<ChannelId>(r)) << std::get<std::string>(r);
    return std::get<ChannelId>(r);
  }
  void start_online() {
    driver.start(loop, events);
    ASSERT_TRUE(run_until(loop, [&] { return driver.state() == DeviceState::online; }));
  }
  void turn() {  // a loop turn of the daemon: its flush() after the writes, then what is posted
    driver.flush();
    settle();
  }
  void drive(ChannelId ch, double us) {  // a loop turn with one write
    driver.write(ch, us);
    turn();
  }
  void release(ChannelId ch) {  // a loop turn with one release
    driver.release(ch);
    turn();
  }
  // Writes `us` to `ch` into a transfer that hangs on the bus; true once it is held there
  // (flush() has returned: the transfer waits on the worker).
  bool write_into_a_hung_bus(ChannelId ch, double us) {
    chip.hang();
    driver.write(ch, us);
    driver.flush();
    return chip.wait_hung();
  }
  // Runs the loop until the driver is off the bus with nothing posted that would start more:
  // the transfers ran on its worker and their reports came back.
  void settle() {
    do {
      loop.restart();
      loop.poll();
      ASSERT_TRUE(run_until(loop, [&] { return !driver.on_bus(); })) << "a transfer that never ended";
      loop.restart();
      loop.poll();
    } while (driver.on_bus());
  }
};

int counts(double us) { return static_cast<int>(std::lround(us / 19988.48 * 4096)); }

TEST(Pca9685Driver, StartRunsTheInitSequenceThenGoesOnline) {
  Rig rig;
  rig.driver.start(rig.loop, rig.events);
  EXPECT_EQ(rig.driver.state(), DeviceState::offline) << "online only after the oscillator wait";
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::online; }));
  EXPECT_EQ(rig.chip.regs[0x00], 0xA0);
  EXPECT_EQ(rig.chip.regs[0x01], 0x04);
  EXPECT_EQ(rig.chip.regs[0xFE], 121);
  ASSERT_GE(rig.chip.log.size(), 5u);
  for (const auto& t : rig.chip.log) {
    if (t.reg == 0xFE) {
      EXPECT_TRUE(t.mode1_before & 0x10) << "PRE_SCALE written while awake";
    }
  }
  ASSERT_FALSE(rig.events.states.empty());
  EXPECT_EQ(rig.events.states.back().second,
            "pca9685 0x40 on /dev/i2c-7: online at 50.0288 Hz (prescale 121, period 19988.5 us)");
}

TEST(Pca9685Driver, AChangeSetIsOneTransferSentByFlush) {
  Rig rig;
  const auto a = rig.out("servo.0"), b = rig.out("servo.3");
  rig.start_online();
  const auto before = rig.chip.log.size();
  rig.driver.write(a, 1500);
  rig.driver.write(b, 1200);
  rig.driver.write(a, 1000);  // the latest value per channel wins
  rig.driver.write(b, 2000);
  EXPECT_EQ(rig.chip.log.size(), before) << "nothing is sent from write() itself";
  rig.loop.restart();
  rig.loop.poll();
  EXPECT_EQ(rig.chip.log.size(), before) << "nor before the change set ends (flush)";
  rig.turn();
  ASSERT_EQ(rig.chip.log.size(), before + 1);
  const auto& t = rig.chip.log.back();
  EXPECT_EQ(t.reg, 0x06);
  EXPECT_EQ(t.bytes.size(), 16u);  // servo.0 .. servo.3
  EXPECT_EQ(rig.chip.on(0), 0);
  EXPECT_EQ(rig.chip.off(0), 205);
  EXPECT_EQ(rig.chip.off(3), 410);
  EXPECT_EQ(rig.chip.off(1), -1) << "an unused channel in the span stays full off";
  EXPECT_EQ(rig.driver.counters().writes_out, 1u);
}

TEST(Pca9685Driver, UnchangedValuesAreNotSentAgain) {
  Rig rig;
  const auto a = rig.out("servo.2");
  rig.start_online();
  rig.drive(a, 1000);
  const auto n = rig.chip.log.size();
  rig.drive(a, 1000.5);  // the same count (205)
  EXPECT_EQ(rig.chip.log.size(), n);
}

TEST(Pca9685Driver, ReleaseGoesFullOffAndTheNextWriteDrivesAgain) {
  Rig rig;
  const auto a = rig.out("servo.5");
  rig.start_online();
  rig.drive(a, 1500);
  EXPECT_EQ(rig.chip.off(5), 307);
  rig.release(a);
  EXPECT_EQ(rig.chip.regs[0x06 + 4 * 5 + 3], 0x10);
  EXPECT_EQ(rig.chip.off(5), -1);
  rig.drive(a, 1500);
  EXPECT_EQ(rig.chip.off(5), 307);
}

TEST(Pca9685Driver, AReleaseRightAfterAWriteSendsThePulseFirst) {
  Rig rig;
  const auto a = rig.out("servo.0"), b = rig.out("servo.1");
  rig.start_online();
  rig.driver.write(a, 1500);
  rig.drive(b, 1500);
  const auto n = rig.chip.log.size();
  rig.driver.write(a, 1000);  // the park value, then the release, in one loop turn
  rig.driver.release(a);
  rig.driver.release(b);      // nothing unsent: released in the first transfer
  rig.turn();
  ASSERT_EQ(rig.chip.log.size(), n + 2);
  EXPECT_EQ(rig.chip.log[n].bytes, (std::vector<std::uint8_t>{0, 0, 0xCD, 0x00, 0, 0, 0x00, 0x10}));
  EXPECT_EQ(rig.chip.log[n + 1].reg, 0x06);
  EXPECT_EQ(rig.chip.log[n + 1].bytes, (std::vector<std::uint8_t>{0, 0, 0x00, 0x10}));
  EXPECT_EQ(rig.chip.off(0), -1);
  EXPECT_EQ(rig.chip.off(1), -1);
}

TEST(Pca9685Driver, AWriteAfterAReleaseInTheSameTurnDrives) {
  Rig rig;
  const auto a = rig.out("servo.0");
  rig.start_online();
  rig.driver.write(a, 1000);
  rig.driver.release(a);
  rig.drive(a, 2000);
  EXPECT_EQ(rig.chip.off(0), 410);
}

TEST(Pca9685Driver, PulsesLongerThanThePeriodAreRefused) {
  Rig rig;
  const auto a = rig.out("servo.0");
  rig.start_online();
  rig.drive(a, 1000);
  rig.driver.write(a, 20000);  // the period is 19988.48 us
  rig.drive(a, -5);
  EXPECT_EQ(rig.chip.off(0), 205);
  EXPECT_EQ(rig.driver.counters().errors, 2u);
}

TEST(Pca9685Driver, UnknownChannelsNameTheValidOnes) {
  Rig rig("outputs: [servo.0, servo.1]\n");
  auto r = rig.driver.bind_output("servo.2");
  ASSERT_TRUE(std::holds_alternative<std::string>(r));
  EXPECT_EQ(std::get<std::string>(r),
            "device 'servos' (pca9685) has no output channel 'servo.2'; its outputs: servo.0, servo.1 (add it to `outputs:`)");
  auto in = rig.driver.bind_input("servo.0");
  ASSERT_TRUE(std::holds_alternative<std::string>(in));
  EXPECT_NE(std::get<std::string>(in).find("has no input channels"), std::string::npos);
  EXPECT_EQ(rig.driver.channels().size(), 2u);
}

TEST(Pca9685Driver, MissingBusIsOfflineWithBusAndAddressThenRetriesWithBackoff) {
  Rig rig;
  const auto a = rig.out("servo.1");
  rig.chip.bus_present = false;
  rig.driver.start(rig.loop, rig.events);
  EXPECT_EQ(rig.driver.state(), DeviceState::offline);
  ASSERT_FALSE(rig.events.states.empty());
  EXPECT_EQ(rig.events.states.back().second,
            "pca9685 0x40 on /dev/i2c-7: cannot open /dev/i2c-7: No such file or directory");
  rig.driver.write(a, 2000);  // kept for when the chip is there
  rig.loop.restart();
  rig.loop.run_for(60ms);
  EXPECT_EQ(rig.driver.state(), DeviceState::offline);
  // Backoff 10, 20, 40 ms: tries at 0, 10, 30 (and 70) ms; a fixed 10 ms would make six.
  EXPECT_GE(rig.chip.attempts, 2);
  EXPECT_LE(rig.chip.attempts, 4);
  EXPECT_EQ(rig.events.states.size(), 1u) << "a retry failing the same way is not reported again";
  rig.chip.bus_present = true;
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::online; }));
  rig.settle();  // the channels' transfer after the init
  EXPECT_EQ(rig.chip.regs[0xFE], 121);
  EXPECT_EQ(rig.chip.off(1), 410);
}

TEST(Pca9685Driver, NackGoesOfflineAndReconnectResendsInitAndEveryChannel) {
  Rig rig;
  const auto a = rig.out("servo.0"), b = rig.out("servo.9");
  rig.start_online();
  rig.driver.write(a, 1000);
  rig.drive(b, 2000);
  rig.release(b);
  // The chip loses power: it stops ACKing, then comes back at its power-on defaults.
  rig.chip.acks = false;
  rig.drive(a, 1100);
  EXPECT_EQ(rig.driver.state(), DeviceState::offline);
  EXPECT_EQ(rig.events.states.back().second,
            "pca9685 0x40 on /dev/i2c-7: write: Remote I/O error (no ACK from the chip)");
  rig.chip = FakePca9685{};
  const int opens = rig.chip.opens;
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::online; }));
  rig.settle();
  EXPECT_GT(rig.chip.opens, opens);
  EXPECT_EQ(rig.chip.regs[0x00], 0xA0);
  EXPECT_EQ(rig.chip.regs[0xFE], 121);
  EXPECT_EQ(rig.chip.off(0), 225);  // 1100 us (225.4 counts), the write made while the chip was gone
  EXPECT_EQ(rig.chip.off(9), -1);   // released stays released
  EXPECT_EQ(rig.chip.log.back().reg, 0x06);
  EXPECT_EQ(rig.chip.log.back().bytes.size(), 40u) << "servo.0 .. servo.9 in one transfer";
  EXPECT_EQ(rig.driver.counters().reconnects, 1u);
}

TEST(Pca9685Driver, StopFlushesTheParkValuesAtOnceAndHoldsByDefault) {
  Rig rig;
  const auto a = rig.out("servo.0");
  rig.start_online();
  rig.drive(a, 1500);
  rig.driver.write(a, 1000);  // the park value, written just before stop(): no loop turn
  rig.driver.stop();
  EXPECT_EQ(rig.chip.off(0), 205);
  EXPECT_EQ(rig.driver.state(), DeviceState::offline);
  rig.turn();
  EXPECT_EQ(rig.chip.off(0), 205) << "hold: the chip keeps pulsing the park value";
}

TEST(Pca9685Driver, StopWithReleaseParksThenGoesFullOff) {
  Rig rig("on_stop: release\n");
  const auto a = rig.out("servo.0"), b = rig.out("servo.2");
  rig.start_online();
  rig.driver.write(a, 1500);
  rig.drive(b, 1500);
  rig.driver.write(a, 1000);
  rig.driver.stop();
  const auto& log = rig.chip.log;
  ASSERT_GE(log.size(), 2u);
  EXPECT_EQ(log[log.size() - 2].bytes[2], 205) << "the park value is sent first";
  EXPECT_EQ(rig.chip.off(0), -1);
  EXPECT_EQ(rig.chip.off(2), -1);
}

TEST(Pca9685Driver, StopDuringTheInitFinishesItThenSendsEveryChannel) {
  Rig rig;
  const auto a = rig.out("servo.4");
  rig.driver.start(rig.loop, rig.events);  // the init is on the worker; its report never runs here
  rig.driver.write(a, 2000);
  rig.driver.stop();
  EXPECT_EQ(rig.chip.regs[0x00], 0xA0);
  EXPECT_EQ(rig.chip.off(4), 410);
  EXPECT_EQ(rig.events.states.back().second, "pca9685 0x40 on /dev/i2c-7: stopped");
}

// A hung bus (a slave holding SDA low) holds each transfer for the adapter's timeout, about a
// second on a Pi. Only the device's worker waits: the loop goes on, and what the panel writes
// meanwhile goes in one transfer, the latest value per channel, when the bus is back.
TEST(Pca9685Driver, AHungBusHoldsItsWorkerNotTheLoopAndTheLatestValuesGoNext) {
  Rig rig;
  const auto a = rig.out("servo.0"), b = rig.out("servo.1");
  rig.start_online();
  rig.drive(a, 1000);
  const auto n = rig.chip.log.size();
  ASSERT_TRUE(rig.write_into_a_hung_bus(a, 1500));
  EXPECT_TRUE(rig.driver.on_bus());
  int turns = 0;
  for (double us : {1600.0, 1700.0}) {  // two loop turns of the daemon while the bus hangs
    boost::asio::post(rig.loop, [&] { ++turns; });
    rig.driver.write(a, us);
    rig.driver.write(b, us - 400);
    rig.driver.flush();
    rig.loop.restart();
    rig.loop.poll();
  }
  EXPECT_EQ(turns, 2) << "the loop ran while the bus hung";
  rig.chip.let_go(true);
  rig.settle();
  ASSERT_EQ(rig.chip.log.size(), n + 2) << "the held transfer, then one with what changed meanwhile";
  EXPECT_EQ(rig.chip.log[n].bytes[2] | (rig.chip.log[n].bytes[3] << 8), counts(1500));
  EXPECT_EQ(rig.chip.off(0), counts(1700));
  EXPECT_EQ(rig.chip.off(1), counts(1300));
  EXPECT_EQ(rig.driver.state(), DeviceState::online);
}

TEST(Pca9685Driver, ATransferTheAdapterGivesUpOnGoesOfflineAndTheChipGetsTheLatestOnceBack) {
  Rig rig;
  const auto a = rig.out("servo.0");
  rig.start_online();
  ASSERT_TRUE(rig.write_into_a_hung_bus(a, 1500));
  rig.driver.write(a, 1700);
  rig.driver.flush();
  rig.chip.let_go(false);
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::offline; }));
  EXPECT_EQ(rig.events.states.back().second, "pca9685 0x40 on /dev/i2c-7: write: Connection timed out");
  ASSERT_TRUE(run_until(rig.loop, [&] { return rig.driver.state() == DeviceState::online; }));
  rig.settle();
  EXPECT_EQ(rig.chip.off(0), counts(1700));
  EXPECT_EQ(rig.driver.counters().reconnects, 1u);
}

// stop() on a hung bus: the park values wait behind the held transfer; stop() gives up after a
// second and says so, and the panel's stop or reload goes on. The worker's thread ends when the
// kernel gives up on the transfer.
TEST(Pca9685Driver, StopOnAHungBusReturnsAfterItsBoundAndSaysTheParkValuesWereNotTaken) {
  Rig rig;
  const auto a = rig.out("servo.0");
  rig.start_online();
  rig.drive(a, 1500);
  const int ended = *rig.chip.ended;
  ASSERT_TRUE(rig.write_into_a_hung_bus(a, 1600));
  rig.driver.write(a, 1000);  // the park value
  rig.driver.stop();
  EXPECT_EQ(rig.driver.state(), DeviceState::offline);
  EXPECT_EQ(rig.events.states.back().second,
            "pca9685 0x40 on /dev/i2c-7: stopped; the bus did not take the park values within 1000 ms (a hung bus: "
            "check the wiring and the chip's power)");
  EXPECT_EQ(rig.driver.counters().errors, 1u);
  // The bus comes back: the park transfer, queued before stop() gave up, still goes out.
  rig.chip.let_go(false);
  ASSERT_TRUE(test::run_loop_until(rig.loop, [&] { return *rig.chip.ended == ended + 2; }, 5s, 1ms));
  EXPECT_EQ(rig.chip.off(0), counts(1000));
}

}  // namespace
}  // namespace pb::i2c
