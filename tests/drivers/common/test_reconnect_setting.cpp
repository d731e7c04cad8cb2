// `reconnect: { first_ms, max_ms }`, the one form every family reads, and the old
// `reconnect_ms: [first, longest]`, still read with a warning that gives the new form.
#include "config/reconnect_setting.hpp"

#include <gtest/gtest.h>

#include "config/panel_config.hpp"
#include "daemon/families/families.hpp"

namespace pb::config {
namespace {

using namespace std::chrono_literals;

const KeyTable& device_keys() {
  static const KeyTable t{.id = "test_device", .keys = {reconnect_key(), reconnect_ms_key()}};
  return t;
}

struct Read {
  Reconnect r;
  std::string messages;
};
Read read(const std::string& yaml) {
  Diagnostics d;
  MapReader m(YAML::Load(yaml), "panel.yaml", d, "devices.stick", &device_keys());
  Read out;
  read_reconnect(m, out.r);
  m.finish();
  out.messages = d.format();
  return out;
}

TEST(ReconnectSetting, TheNewFormIsRead) {
  const auto r = read("reconnect: { first_ms: 100, max_ms: 2000 }\n");
  EXPECT_EQ(r.messages, "");
  EXPECT_EQ(r.r, (Reconnect{100ms, 2000ms}));
}

TEST(ReconnectSetting, AbsentKeepsTheFamilysDefaults) {
  const auto r = read("{}\n");
  EXPECT_EQ(r.r, Reconnect{});
  EXPECT_EQ(r.r.first, 250ms);
  EXPECT_EQ(r.r.max, 5000ms);
}

TEST(ReconnectSetting, TheOldFormIsReadWithAWarningGivingTheNewOne) {
  const auto r = read("reconnect_ms: [50, 200]\n");
  EXPECT_EQ(r.r, (Reconnect{50ms, 200ms}));
  EXPECT_EQ(r.messages,
            "panel.yaml:1:15: warning: devices.stick.reconnect_ms: reconnect_ms is the old form; write reconnect: { "
            "first_ms: 50, max_ms: 200 }\n");
}

TEST(ReconnectSetting, OutOfOrderOrOutOfRangeIsAnErrorAndKeepsTheDefaults) {
  auto r = read("reconnect: { first_ms: 3000, max_ms: 1000 }\n");
  EXPECT_EQ(r.r, Reconnect{});
  EXPECT_EQ(r.messages,
            "panel.yaml:1:12: error: devices.stick.reconnect: expected 10 <= first_ms <= max_ms <= 3600000, got "
            "first_ms 3000, max_ms 1000\n");
  r = read("reconnect: { first_ms: 1 }\n");
  EXPECT_NE(r.messages.find("devices.stick.reconnect.first_ms: 1 is out of range; valid: from 10 to 3600000"),
            std::string::npos)
      << r.messages;
  r = read("reconnect: { frist_ms: 100 }\n");
  EXPECT_NE(r.messages.find("unknown key 'frist_ms' (did you mean 'first_ms'?)"), std::string::npos) << r.messages;
}

// Every family that reconnects reads the old key (and Modbus its own old pair) with the same
// warning: tests/config/fixtures/valid/deprecated-keys.yaml has each of them once.
TEST(ReconnectSetting, EveryFamilyReadsTheOldKeysWithAWarning) {
  Diagnostics d;
  auto panel = load_panel(std::string(PB_SOURCE_DIR) + "/tests/config/fixtures/valid/deprecated-keys.yaml", d);
  ASSERT_TRUE(panel) << d.format();
  const auto devices = daemon::parse_devices(*panel, d);
  EXPECT_EQ(devices.size(), 9u) << d.format();
  EXPECT_EQ(d.error_count(), 0u) << d.format();
  std::vector<std::string> warned;
  for (const auto& item : d.items()) warned.push_back(item.message.substr(0, item.message.find(':')));
  EXPECT_EQ(warned, (std::vector<std::string>{"devices.stick.reconnect_ms", "devices.io.backoff_initial_ms",
                                              "devices.io2.reconnect_ms", "devices.bus.reconnect_ms",
                                              "devices.pins.reconnect_ms", "devices.servos.reconnect_ms",
                                              "devices.trim.reconnect_ms", "devices.steppers.reconnect_ms",
                                              "devices.radio.reconnect_ms"}));
  for (const auto& item : d.items()) EXPECT_NE(item.message.find("; write reconnect: { first_ms: "), std::string::npos);
}

}  // namespace
}  // namespace pb::config
