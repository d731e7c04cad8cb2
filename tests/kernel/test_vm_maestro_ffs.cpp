// Runs INSIDE the test VM: the Maestro driver on native USB (libusb) against a USB device that
// answers as a Maestro does. dummy_hcd plus a configfs gadget with a FunctionFS function
// (vendor 0x1ffb, a Maestro product id, vendor-specific interface) whose ep0 this test serves: it
// records every control request the driver makes (bRequest, wValue, wIndex) and answers
// GET_VARIABLES (and GET_SERVO_SETTINGS) with positions and errors chosen here.
// One gadget per VM: each TEST runs in its own VM (--gtest_filter in tests/kernel/CMakeLists.txt).
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <functional>
#include <variant>

#include "drivers/maestro/maestro_driver.hpp"
#include "maestro_gadgets.hpp"
#include "support/driver_events.hpp"
#include "support/run_loop.hpp"

namespace pb::maestro {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;
using pb::testing::SetupRecord;

using Recorder = pb::test::LoggingRecorder;

bool run_until(boost::asio::io_context& loop, const std::function<bool()>& done, std::chrono::milliseconds limit = 15000ms) {
  return test::run_loop_until(loop, done, limit, 10ms);
}

ChannelId id(const drivers::BindResult& r) { return pb::test::bound_channel(r); }

std::string show(const SetupRecord& r) {
  char b[64];
  std::snprintf(b, sizeof b, "%02x %02x %04x %04x %u", r.request_type, r.request, r.value, r.index, r.length);
  return b;
}

// The vendor requests of the Maestro (bmRequestType 0x40/0xC0), in order; the standard ones the
// host makes itself (GET_DESCRIPTOR, SET_CONFIGURATION) never reach the function.
std::vector<std::string> vendor(const std::vector<SetupRecord>& all) {
  std::vector<std::string> out;
  for (const auto& r : all)
    if ((r.request_type & 0x60) == 0x40) out.push_back(show(r));
  return out;
}

TEST(MaestroOnFunctionFsGadget, ControlRequestsAndDecodedVariables) {
  std::mutex m;
  std::uint16_t errors = 0, position0 = 6000, position3 = 4000;
  auto answer = [&](const SetupRecord& r) {
    std::vector<std::uint8_t> v;
    if (r.request != 0x83) return v;  // only GET_VARIABLES is expected of a Micro Maestro
    std::lock_guard lock(m);
    v.assign(140, 0);  // MicroMaestroVariables (98 bytes) + 6 x ServoStatus (7 bytes)
    v[2] = errors & 0xFF, v[3] = errors >> 8;
    v[98] = position0 & 0xFF, v[99] = position0 >> 8;
    v[98 + 21] = position3 & 0xFF, v[98 + 22] = position3 >> 8;
    return v;
  };
  pb::testing::FfsMaestro device(0x0089, "00012345", answer);

  boost::asio::io_context loop;
  MaestroSettings s;
  s.serial = "00012345";
  s.channels[0] = {20, 5};
  s.channels[3] = {std::nullopt, 9};
  s.poll = 200ms;
  s.reconnect.first = 100ms;
  s.reconnect.max = 500ms;
  MaestroDriver drv("maestro", s);
  const auto servo0 = id(drv.bind_output("servo.0"));
  const auto pos0 = id(drv.bind_input("position.0"));
  const auto pos3 = id(drv.bind_input("position.3"));
  const auto err = id(drv.bind_input("errors"));
  Recorder rec;
  drv.write(servo0, 1500);
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return rec.samples.size() >= 3; })) << rec.reason;
  EXPECT_NE(rec.reason.find("Micro Maestro 6 on USB 1ffb:0089 serial 00012345"), std::string::npos) << rec.reason;
  EXPECT_EQ(rec.samples[0], (std::pair<ChannelId, double>{pos0, 1500.0}));
  EXPECT_EQ(rec.samples[1], (std::pair<ChannelId, double>{pos3, 1000.0}));
  EXPECT_EQ(rec.samples[2], (std::pair<ChannelId, double>{err, 0.0}));
  EXPECT_EQ(drv.state(), DeviceState::online);
  {
    const auto v = vendor(device.requests());
    ASSERT_GE(v.size(), 5u);
    EXPECT_EQ(v[0], "40 84 0014 0000 0");  // SET_SERVO_VARIABLE speed 20, servo 0
    EXPECT_EQ(v[1], "40 84 0005 0080 0");  // acceleration 5: servo | 0x80
    EXPECT_EQ(v[2], "40 84 0009 0083 0");  // acceleration 9, servo 3
    EXPECT_EQ(v[3], "40 85 1770 0000 0");  // SET_TARGET 6000 (1500 us), servo 0
    EXPECT_EQ(v[4], "c0 83 0000 0000 140");  // GET_VARIABLES
  }

  {
    std::lock_guard lock(m);
    errors = 0x0020 | 0x0040;  // serial_timeout, script_stack
    position0 = 5000;
  }
  drv.write(servo0, 1250);
  drv.flush();
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::degraded; })) << rec.reason;
  EXPECT_EQ(rec.reason, "device 'maestro' (maestro): errors: serial_timeout, script_stack");
  {
    std::lock_guard lock(m);
    errors = 0;  // what CLEAR_ERRORS does on a real Maestro
  }
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; })) << rec.reason;
  bool saw_pos = false, saw_err = false;
  for (const auto& [c, v] : rec.samples) {
    saw_pos |= c == pos0 && v == 1250.0;
    saw_err |= c == err && v == 96.0;
  }
  EXPECT_TRUE(saw_pos);
  EXPECT_TRUE(saw_err);
  drv.release(servo0);
  run_until(loop, [] { return false; }, 300ms);
  const auto v = vendor(device.requests());
  auto has = [&](const std::string& r) { return std::find(v.begin(), v.end(), r) != v.end(); };
  EXPECT_TRUE(has("40 85 1388 0000 0"));  // SET_TARGET 5000 (1250 us)
  EXPECT_TRUE(has("40 86 0000 0000 0"));  // CLEAR_ERRORS after errors were read
  EXPECT_TRUE(has("40 85 0000 0000 0"));  // release: target 0 (no pulses)
  for (const auto& r : v) std::printf("request %s\n", r.c_str());
  drv.stop();
}

// A Mini Maestro reads its errors with GET_VARIABLES (8 bytes) and its channels with
// GET_SERVO_SETTINGS (7 bytes a channel); the product id tells the driver which and how many.
TEST(MaestroOnFunctionFsGadget, MiniMaestro12ReadsServoSettingsAndChecksChannelCount) {
  auto answer = [](const SetupRecord& r) {
    std::vector<std::uint8_t> v;
    if (r.request == 0x83) v = {0, 0, 0x02, 0x00, 0, 0, 1, 0};  // errors: serial_overrun
    if (r.request == 0x87) {
      v.assign(12 * 7, 0);
      v[11 * 7] = 0xB0, v[11 * 7 + 1] = 0x1D;  // channel 11 at 7600 (1900 us)
    }
    return v;
  };
  pb::testing::FfsMaestro device(0x008a, "00077777", answer);
  boost::asio::io_context loop;
  MaestroSettings s;
  s.poll = 200ms;
  s.reconnect.first = 100ms;
  s.reconnect.max = 500ms;
  Recorder rec;
  {
    // Channel 12 does not exist on a Mini Maestro 12: found, but refused with the reason.
    MaestroDriver wrong("wide", s);
    id(wrong.bind_output("servo.12"));
    wrong.start(loop, rec);
    ASSERT_TRUE(run_until(loop, [&] { return rec.reason.find("has 12 channels") != std::string::npos; })) << rec.reason;
    EXPECT_EQ(rec.reason,
              "device 'wide' (maestro): Mini Maestro 12 on USB 1ffb:008a serial 00077777 has 12 channels, but channel 12 "
              "is used (set `model:` to the one you have)");
    wrong.stop();
  }
  MaestroDriver drv("mini", s);
  const auto servo11 = id(drv.bind_output("servo.11"));
  const auto pos11 = id(drv.bind_input("position.11"));
  const auto err = id(drv.bind_input("errors"));
  drv.write(servo11, 1900);
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return rec.samples.size() >= 2; })) << rec.reason;
  EXPECT_EQ(rec.samples[0], (std::pair<ChannelId, double>{pos11, 1900.0}));
  EXPECT_EQ(rec.samples[1], (std::pair<ChannelId, double>{err, 2.0}));
  EXPECT_EQ(drv.state(), DeviceState::degraded);
  EXPECT_EQ(rec.reason, "device 'mini' (maestro): errors: serial_overrun");
  const auto v = vendor(device.requests());
  ASSERT_GE(v.size(), 4u);
  EXPECT_EQ(v[0], "40 85 1db0 000b 0");    // SET_TARGET 7600, servo 11
  EXPECT_EQ(v[1], "c0 83 0000 0000 8");    // GET_VARIABLES: MiniMaestroVariables
  EXPECT_EQ(v[2], "c0 87 0000 0000 84");   // GET_SERVO_SETTINGS: 12 x ServoStatus
  EXPECT_EQ(v[3], "40 86 0000 0000 0");    // CLEAR_ERRORS
  drv.stop();
}

}  // namespace
}  // namespace pb::maestro
