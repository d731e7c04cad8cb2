// The output test mode of the web console against the real binary: an output taken from its
// inputs and driven in device units (within its limits), owned by one page, ended by the page,
// by the page closing or by the idle time, and given back by its slew, also from a device
// value its calibration cannot reach; lamps all lit; "set zero" only where a device keeps a
// position (a stepper: drivers/stepper's own test), refused elsewhere with the reason.
#include <gtest/gtest.h>

#include "support/recording_check.hpp"
#include "web_fixture.hpp"

namespace pb::test {
namespace {

using nlohmann::json;

TEST(WebConsoleTestMode, DrivesAnOutputAndGivesItBackByItsSlew) {
  WebDaemon d(kWebPanel, {}, {"PB_TEST_CONSOLE_IDLE=1"});
  ASSERT_NE(d.port(), 0) << d.log();
  ASSERT_TRUE(settled(d.wait_for(settled)));
  WsClient ws;
  std::string err;
  ASSERT_TRUE(ws.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)) << err;
  ws.send(R"({"op":"test","output":0,"value":5000})");  // clamped to the limits
  auto s = d.wait_for([](const json& s) { return s["outputs"][0]["testing"] == true; });
  EXPECT_EQ(s["outputs"][0]["device_value"], 2100.0);
  ws.send(R"({"op":"test","output":0,"value":1200})");
  s = d.wait_for([](const json& s) { return s["outputs"][0]["device_value"] == 1200.0; });
  ASSERT_EQ(s["outputs"][0]["device_value"], 1200.0);
  // A second console cannot take it.
  WsClient other;
  ASSERT_TRUE(other.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)) << err;
  other.send(R"({"op":"test","output":0,"value":1300})");
  bool refused = false;
  for (int i = 0; i < 50 && !refused; ++i) {
    auto m = other.read(5);
    if (!m) break;
    auto j = json::parse(*m);
    refused = j["type"] == "reply" && j["ok"] == false;
  }
  EXPECT_TRUE(refused);
  ws.send(R"({"op":"test_end","output":0})");
  s = d.wait_for([](const json& s) { return s["outputs"][0]["testing"] == false && s["outputs"][0]["device_value"] == 1500.0; });
  EXPECT_EQ(s["outputs"][0]["device_value"], 1500.0);
  // Closing the page ends its tests; so does the idle time (1 s here, 60 s in service).
  ws.send(R"({"op":"test","output":0,"value":1000})");
  d.wait_for([](const json& s) { return s["outputs"][0]["device_value"] == 1000.0; });
  ws.close();
  s = d.wait_for([](const json& s) { return s["outputs"][0]["testing"] == false && s["outputs"][0]["device_value"] == 1500.0; });
  EXPECT_EQ(s["outputs"][0]["device_value"], 1500.0);
  other.send(R"({"op":"test","output":0,"value":1100})");
  s = d.wait_for([](const json& s) { return s["outputs"][0]["testing"] == true; });
  s = d.wait_for([](const json& s) { return s["outputs"][0]["testing"] == false && s["outputs"][0]["device_value"] == 1500.0; });
  EXPECT_EQ(s["outputs"][0]["device_value"], 1500.0);
  EXPECT_NE(d.log().find("idle"), std::string::npos);
  // Lamps: all lit, then given back.
  WsClient lamps;
  ASSERT_TRUE(lamps.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)) << err;
  lamps.send(R"({"op":"lamps","on":true})");
  s = d.wait_for([](const json& s) { return s["outputs"][1]["testing"] == true; });
  EXPECT_EQ(s["outputs"][1]["device_value"], 1.0);
  lamps.send(R"({"op":"lamps","on":false})");
  s = d.wait_for([](const json& s) { return s["outputs"][1]["testing"] == false; });
  EXPECT_EQ(d.stop(), 0);
  // Every return from the test mode moved by the output's slew: 400 degrees/s = 1481 us/s.
  const auto writes = recorded_writes(d.record(), "gauges", "servo.0");
  std::vector<recording::Write> after_1200;
  bool seen = false;
  for (const auto& [t, v] : writes) {
    if (v == 1200.0) seen = true;
    if (seen && v != 1000.0 && v != 1100.0) after_1200.push_back({t, v});
    if (seen && v == 1500.0) break;
  }
  ASSERT_GE(after_1200.size(), 3u);
  recording::OutputRule rule;
  rule.park = 1000;
  rule.rate = 400.0 * 1000.0 / 270.0;
  EXPECT_EQ(recording::describe(recording::check_writes("gauges/servo.0", after_1200, {}, rule)), "");
}

TEST(WebConsoleTestMode, AReturnFromPastTheTableEndSlewsInsteadOfJumping) {
  // The table ends at 2000 us (270 degrees); the user drove the servo to 2100 (within the
  // limits). Leaving the test mode must not jump to 2000: the recording's checker judges
  // every write from 2100 back to the live 1500 against the output's own rate.
  WebDaemon d(kWebPanel);
  ASSERT_NE(d.port(), 0) << d.log();
  ASSERT_TRUE(settled(d.wait_for(settled)));
  WsClient ws;
  std::string err;
  ASSERT_TRUE(ws.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)) << err;
  ws.send(R"({"op":"test","output":0,"value":2100})");
  auto s = d.wait_for([](const json& s) { return s["outputs"][0]["device_value"] == 2100.0; });
  ASSERT_EQ(s["outputs"][0]["device_value"], 2100.0);
  ws.send(R"({"op":"test_end","output":0})");
  s = d.wait_for([](const json& s) { return s["outputs"][0]["testing"] == false && s["outputs"][0]["device_value"] == 1500.0; });
  EXPECT_EQ(s["outputs"][0]["device_value"], 1500.0);
  EXPECT_EQ(d.stop(), 0);
  const auto writes = recorded_writes(d.record(), "gauges", "servo.0");
  std::vector<recording::Write> back;
  bool seen = false;
  for (const auto& [t, v] : writes) {
    if (v == 2100.0) seen = true;
    if (seen) back.push_back({t, v});
    if (seen && v == 1500.0) break;
  }
  ASSERT_GE(back.size(), 3u);
  // On the way: values between the table's end and the test value, not only 2100 then 2000.
  bool beyond_table = false;
  for (const auto& w : back) beyond_table = beyond_table || (w.value > 2000.0 && w.value < 2100.0);
  EXPECT_TRUE(beyond_table);
  recording::OutputRule rule;
  rule.park = 1000;
  rule.rate = 400.0 * 1000.0 / 270.0;
  EXPECT_EQ(recording::describe(recording::check_writes("gauges/servo.0", back, {}, rule)), "");
  EXPECT_EQ(recording::describe(recording::check_recording_file(d.record())), "");
}

TEST(WebConsoleTestMode, SetZeroNeedsTheTestModeAndADeviceThatKeepsAPosition) {
  WebDaemon d(kWebPanel);
  ASSERT_NE(d.port(), 0) << d.log();
  ASSERT_TRUE(settled(d.wait_for(settled)));
  WsClient ws;
  std::string err;
  ASSERT_TRUE(ws.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)) << err;
  ws.send(R"({"op":"set_zero","output":0})");
  auto r = reply_to(ws, "set_zero");
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["ok"], false);
  EXPECT_NE(r["error"].get<std::string>().find("test mode"), std::string::npos) << r.dump();
  ws.send(R"({"op":"test","output":0,"value":1200})");
  ASSERT_EQ(reply_to(ws, "test")["ok"], true);
  ws.send(R"({"op":"set_zero","output":0})");
  r = reply_to(ws, "set_zero");
  EXPECT_EQ(r["ok"], false);
  const std::string why = r["error"];
  EXPECT_NE(why.find("driver sim"), std::string::npos) << why;
  EXPECT_NE(why.find("only steppers"), std::string::npos) << why;
  // Nothing changed: the servo is where the test put it; the state names each output's driver.
  const auto s = d.snapshot();
  EXPECT_EQ(s["outputs"][0]["device_value"], 1200.0);
  EXPECT_EQ(s["outputs"][0]["driver"], "sim");
}

}  // namespace
}  // namespace pb::test
