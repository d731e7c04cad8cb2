// Runs INSIDE the test VM (tests/kernel/runvm.sh) against the real kernel I2C stack: i2c-dev
// and i2c-stub (`chip_addr=0x40`: a register file at 0x40 on an SMBus-only adapter). The
// driver opens /dev/i2c-N, finds no I2C_FUNC_I2C and writes SMBus I2C blocks; the test reads
// the registers back with SMBus byte reads.
#include <boost/asio/io_context.hpp>
#include <functional>
#include <gtest/gtest.h>

#include "config/yaml_reader.hpp"
#include "drivers/pca9685/i2c_dev.hpp"
#include "drivers/pca9685/pca9685_driver.hpp"
#include "tests/kernel/i2c_stub.hpp"
#include "support/run_loop.hpp"
#include "support/settings_parse.hpp"

namespace pb::i2c {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;

struct Events : drivers::DriverEvents {
  std::string last_reason;
  void on_sample(ChannelId, double, drivers::Clock::time_point) override {}
  void on_state(DeviceState, std::string_view why) override { last_reason = std::string(why); }
};

bool run_until(boost::asio::io_context& loop, const std::function<bool()>& done, std::chrono::seconds limit = 30s) {
  return test::run_loop_until(loop, done, limit, 5ms);
}

Pca9685Settings settings(const std::string& yaml) {
  return test::accepted(yaml, "devices.servos", parse_pca9685_settings);
}

ChannelId out(Pca9685Driver& d, std::string_view name) {
  auto r = d.bind_output(name);
  EXPECT_TRUE(std::holds_alternative<ChannelId>(r)) << std::get<std::string>(r);
  return std::get<ChannelId>(r);
}

class Pca9685OnStub : public ::testing::Test {
 protected:
  void SetUp() override {
    bus_ = vmtest::find_i2c_stub_bus();
    ASSERT_FALSE(bus_.empty()) << "no 'SMBus stub driver' adapter in /sys/class/i2c-dev (i2c-dev, i2c-stub loaded?)";
    peek_ = std::make_unique<vmtest::I2cPeek>(bus_, 0x40);
    ASSERT_TRUE(peek_->ok());
    // The stub starts with zeros; make it look like another program left the chip awake at
    // 200 Hz with channel 1 driven.
    ASSERT_TRUE(peek_->set(0x00, 0x00));
    ASSERT_TRUE(peek_->set(0xFE, 30));
    ASSERT_TRUE(peek_->set(0x0C, 0x55));
  }
  std::string yaml(const std::string& extra = "") const { return "bus: " + bus_ + "\naddress: 0x40\n" + extra; }
  std::uint8_t reg(std::uint8_t r) const { return peek_->byte(r).value_or(0xEE); }

  std::string bus_;
  std::unique_ptr<vmtest::I2cPeek> peek_;
  boost::asio::io_context loop_;
  Events events_;
};

TEST_F(Pca9685OnStub, TheStubIsSmbusOnlySoBlocksAreUsed) {
  std::string why;
  auto dev = I2cDev::open(bus_, 0x40, why);
  ASSERT_TRUE(dev) << why;
  EXPECT_EQ(dev->mode(), WriteMode::smbus_block);
}

TEST_F(Pca9685OnStub, InitLeavesExactModeAndPrescaleBytes) {
  Pca9685Driver d("servos", settings(yaml()));
  d.start(loop_, events_);
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::online; })) << events_.last_reason;
  EXPECT_EQ(reg(0x00), 0xA0);  // RESTART | AI (the stub keeps what was written; a chip reads 0x20)
  EXPECT_EQ(reg(0x01), 0x04);  // OUTDRV
  EXPECT_EQ(reg(0xFE), 121);   // 50 Hz at 25 MHz
  d.stop();
}

TEST_F(Pca9685OnStub, PrescaleAt27MHzOscillator) {
  Pca9685Driver d("servos", settings(yaml("oscillator: 27000000\n")));
  const auto a = out(d, "servo.0"), b = out(d, "servo.1");
  d.start(loop_, events_);
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::online; })) << events_.last_reason;
  EXPECT_EQ(reg(0xFE), 131);
  d.write(a, 1000);
  d.write(b, 2000);
  d.flush();
  ASSERT_TRUE(run_until(loop_, [&] { return peek_->pca9685_off(1) == 409; })) << peek_->pca9685_off(1);
  EXPECT_EQ(peek_->pca9685_off(0), 205);  // 204.55
  d.stop();
}

TEST_F(Pca9685OnStub, PulsesLandAsExactLedBytes) {
  Pca9685Driver d("servos", settings(yaml()));
  const auto a = out(d, "servo.0"), b = out(d, "servo.1");
  d.start(loop_, events_);
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::online; })) << events_.last_reason;
  d.write(a, 1000);
  d.write(b, 2000);
  d.flush();
  ASSERT_TRUE(run_until(loop_, [&] { return reg(0x0C) == 0x9A; }));
  EXPECT_EQ(reg(0x06), 0x00);  // LED0_ON_L
  EXPECT_EQ(reg(0x07), 0x00);  // LED0_ON_H
  EXPECT_EQ(reg(0x08), 0xCD);  // LED0_OFF_L: 205
  EXPECT_EQ(reg(0x09), 0x00);  // LED0_OFF_H
  EXPECT_EQ(reg(0x0A), 0x00);
  EXPECT_EQ(reg(0x0B), 0x00);
  EXPECT_EQ(reg(0x0C), 0x9A);  // LED1_OFF_L: 410 = 0x19A
  EXPECT_EQ(reg(0x0D), 0x01);
  d.stop();
}

TEST_F(Pca9685OnStub, AllSixteenChannelsInTwoBlocks) {
  Pca9685Driver d("servos", settings(yaml()));
  std::vector<ChannelId> ch;
  for (int c = 0; c < 16; ++c) ch.push_back(out(d, "servo." + std::to_string(c)));
  d.start(loop_, events_);
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::online; })) << events_.last_reason;
  const auto writes = d.counters().writes_out;
  for (int c = 0; c < 16; ++c) d.write(ch[c], 1000 + 50.0 * c);
  d.flush();
  ASSERT_TRUE(run_until(loop_, [&] { return d.counters().writes_out > writes; }));
  EXPECT_EQ(d.counters().writes_out, writes + 1) << "one transfer for a change set of sixteen";
  for (int c = 0; c < 16; ++c) {
    const int expected = static_cast<int>(std::lround((1000 + 50.0 * c) / 19988.48 * 4096));
    EXPECT_EQ(peek_->pca9685_off(c), expected) << "servo." << c;
  }
  d.stop();
}

TEST_F(Pca9685OnStub, ReleaseSetsTheFullOffBit) {
  Pca9685Driver d("servos", settings(yaml()));
  const auto a = out(d, "servo.2");
  d.start(loop_, events_);
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::online; })) << events_.last_reason;
  d.write(a, 1500);
  d.flush();
  ASSERT_TRUE(run_until(loop_, [&] { return peek_->pca9685_off(2) == 307; }));
  d.release(a);
  ASSERT_TRUE(run_until(loop_, [&] { return reg(0x06 + 8 + 3) == 0x10; })) << int(reg(0x11));
  EXPECT_EQ(reg(0x06 + 8 + 2), 0x00);
  d.write(a, 1500);
  d.flush();
  ASSERT_TRUE(run_until(loop_, [&] { return peek_->pca9685_off(2) == 307; }));
  d.stop();
}

TEST_F(Pca9685OnStub, StopWithReleaseLeavesEveryBoundChannelFullOff) {
  Pca9685Driver d("servos", settings(yaml("on_stop: release\n")));
  const auto a = out(d, "servo.3");
  d.start(loop_, events_);
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::online; })) << events_.last_reason;
  d.write(a, 1500);
  d.flush();
  ASSERT_TRUE(run_until(loop_, [&] { return peek_->pca9685_off(3) == 307; }));
  d.write(a, 1000);
  d.stop();
  EXPECT_EQ(peek_->pca9685_off(3), -1);
}

TEST_F(Pca9685OnStub, NoChipAtTheAddressIsOfflineNamingBusAndAddress) {
  Pca9685Driver d("servos", settings("bus: " + bus_ + "\naddress: 0x41\nreconnect: { first_ms: 20, max_ms: 40 }\n"));
  d.start(loop_, events_);
  EXPECT_EQ(d.state(), DeviceState::offline);
  // The init's first write finds no ACK on the worker; its report names the bus and address.
  ASSERT_TRUE(run_until(loop_, [&] { return !events_.last_reason.empty(); }, 5s));
  EXPECT_NE(events_.last_reason.find("pca9685 0x41 on " + bus_ + ": "), std::string::npos) << events_.last_reason;
  // Retried with backoff, still not there.
  ASSERT_TRUE(run_until(loop_, [&] { return d.counters().errors >= 2u; }, 5s)) << events_.last_reason;
  EXPECT_EQ(d.state(), DeviceState::offline);
  EXPECT_GE(d.counters().errors, 2u) << "retries happened";
  d.stop();
}

TEST_F(Pca9685OnStub, MissingBusIsOfflineNamingIt) {
  Pca9685Driver d("servos", settings("bus: /dev/i2c-99\n"));
  d.start(loop_, events_);
  EXPECT_EQ(d.state(), DeviceState::offline);
  EXPECT_EQ(events_.last_reason,
            "pca9685 0x40 on /dev/i2c-99: cannot open /dev/i2c-99: No such file or directory (no such "
            "adapter, or i2c-dev not loaded: modprobe i2c-dev)");
  d.stop();
}

}  // namespace
}  // namespace pb::i2c
