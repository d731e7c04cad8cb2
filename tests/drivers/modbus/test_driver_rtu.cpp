// The driver over RTU: a libmodbus server on one end of a socat pty pair, the driver on the
// other. A silent unit beside an answering one, a reply with a bad CRC, and the "adapter"
// unplugged (socat killed, its device nodes gone) and plugged back in.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "support/driver_rig.hpp"
#include "support/event_recorder.hpp"
#include "support/socat_pair.hpp"
#include "support/test_server.hpp"

namespace pb::modbus::testing {
namespace {

using drivers::DeviceState;

std::string temp_dir() {
  static int n = 0;
  auto dir = std::filesystem::path(::testing::TempDir()) /
             ("modbus_rtu_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
  std::filesystem::create_directories(dir);
  return dir.string();
}

class RtuDriver : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(line.start()) << "socat did not create " << line.a() << " and " << line.b();
    server = TestServer::rtu(line.b(), 115200, 1);
    ASSERT_TRUE(server->start());
    RtuBus bus;
    bus.port = line.a();
    bus.baud = 115200;
    bus.parity = 'N';
    settings = fast_settings(bus);
  }
  void TearDown() override {
    if (driver) driver->stop();
    if (server) server->stop();
    line.kill();
    std::filesystem::remove_all(dir);
  }
  ModbusDriver& make() {
    driver = std::make_unique<ModbusDriver>("panel", with_units(settings));
    return *driver;
  }
  void start() { driver->start(loop.io, rec); }

  std::string dir = temp_dir();
  SocatPair line{dir};
  std::unique_ptr<TestServer> server;
  ModbusSettings settings;
  EventRecorder rec;
  LoopThread loop;
  std::unique_ptr<ModbusDriver> driver;
};

TEST_F(RtuDriver, ReadsAndWritesBothDirections) {
  server->set_holding(0, {0x5678, 0x1234});
  server->set_coil(7, true);
  settings.channels = {input("u32", 1, Table::holding, 0, ValueType::u32, WordOrder::CDAB),
                       input("coil", 1, Table::coil, 7), output("out", 1, Table::holding, 40, ValueType::s16),
                       output("lamp", 1, Table::coil, 8)};
  auto& d = make();
  const auto u32 = bound(d.bind_input("u32")), coil = bound(d.bind_input("coil"));
  const auto out = bound(d.bind_output("out")), lamp = bound(d.bind_output("lamp"));
  start();
  EXPECT_TRUE(rec.wait_value(u32, 0x12345678));
  EXPECT_TRUE(rec.wait_value(coil, 1));
  d.write(out, -3);
  d.write(lamp, 1);
  d.flush();
  EXPECT_TRUE(eventually([&] { return server->holding(40) == 0xfffd && server->coil(8); }));
  EXPECT_TRUE(rec.wait_state(DeviceState::online));
}

TEST_F(RtuDriver, SilentUnitTwoDoesNotStallUnitOne) {
  settings.channels = {input("one", 1, Table::holding, 0), input("two", 2, Table::holding, 0)};
  settings.response_timeout = 100ms;
  auto& d = make();
  const auto one = bound(d.bind_input("one"));
  bound(d.bind_input("two"));
  start();
  EXPECT_TRUE(eventually([&] { return unit_state(d, 2) == DeviceState::offline && unit_state(d, 1) == DeviceState::online; }));
  EXPECT_TRUE(rec.wait_state(DeviceState::degraded));
  for (std::uint16_t v = 1; v <= 5; ++v) {
    server->set_holding(0, {v});
    EXPECT_TRUE(rec.wait_value(one, v));
  }
  EXPECT_NE(d.reason().find("unit 2"), std::string::npos) << d.reason();
}

TEST_F(RtuDriver, ReplyWithABadCrcIsRetriedAndCounted) {
  server->set_holding(0, {9});
  settings.channels = {input("v", 1, Table::holding, 0)};
  auto& d = make();
  const auto v = bound(d.bind_input("v"));
  start();
  ASSERT_TRUE(rec.wait_value(v, 9));
  ASSERT_TRUE(rec.wait_state(DeviceState::online));
  const auto states_before = rec.locked([&] { return rec.states.size(); });
  server->garble_next(1);
  ASSERT_TRUE(eventually([&] { return d.counters().errors >= 1; }));
  server->set_holding(0, {10});
  EXPECT_TRUE(rec.wait_value(v, 10));
  // The retry made up for the broken frame: the unit never left online.
  EXPECT_EQ(rec.locked([&] { return rec.states.size(); }), states_before);
  EXPECT_EQ(d.state(), DeviceState::online);
}

TEST_F(RtuDriver, UnpluggedAdapterIsOfflineUntilItComesBackThenOutputsAreRewritten) {
  settings.channels = {input("v", 1, Table::holding, 0), output("out", 1, Table::holding, 50)};
  auto& d = make();
  const auto v = bound(d.bind_input("v"));
  const auto out = bound(d.bind_output("out"));
  server->set_holding(0, {1});
  start();
  d.write(out, 123);
  d.flush();
  ASSERT_TRUE(rec.wait_value(v, 1));
  ASSERT_TRUE(eventually([&] { return server->holding(50) == 123; }));

  server->stop();
  line.kill();  // both device nodes disappear
  ASSERT_TRUE(rec.wait_state(DeviceState::offline));
  EXPECT_TRUE(eventually([&] { return d.reason().find(line.a()) != std::string::npos; })) << d.reason();

  ASSERT_TRUE(line.start());
  server->clear();
  server->set_holding(0, {2});
  ASSERT_TRUE(server->start());
  EXPECT_TRUE(rec.wait_value(v, 2));
  EXPECT_TRUE(eventually([&] { return server->holding(50) == 123; }));
  EXPECT_TRUE(rec.wait_state(DeviceState::online));
  EXPECT_GE(d.counters().reconnects, 1u);
}

TEST_F(RtuDriver, Rs485OnAPortWithoutItSaysSo) {
  std::get<RtuBus>(settings.bus).rs485 = true;
  settings.channels = {input("v", 1, Table::holding, 0)};
  auto& d = make();
  bound(d.bind_input("v"));
  start();
  EXPECT_TRUE(eventually([&] { return d.reason().find("RS-485") != std::string::npos; })) << d.reason();
  EXPECT_EQ(d.state(), DeviceState::offline);
}

}  // namespace
}  // namespace pb::modbus::testing
