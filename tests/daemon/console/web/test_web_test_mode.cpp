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

// The servo's slew: 400 degrees/s over a 270 degree, 1000 us table.
recording::OutputRule servo_rule() {
  recording::OutputRule rule;
  rule.park = 1000;
  rule.rate = 400.0 * 1000.0 / 270.0;
  return rule;
}

// The recorded writes of the servo from the first `from` on, up to its live 1500 again.
std::vector<recording::Write> return_from(const std::string& record, double from) {
  std::vector<recording::Write> back;
  bool seen = false;
  for (const auto& [t, v] : recorded_writes(record, "gauges", "servo.0")) {
    if (v == from) seen = true;
    if (seen) back.push_back({t, v});
    if (seen && v == 1500.0) break;
  }
  return back;
}

// A return from `from` to 1500 that slews: the last write is the live value, there are values
// on the way (not one step), every step is within the rate, and the whole recording holds the
// output guarantee (its checker judges the first write after the test mode from the last one
// inside it).
void expect_slewed_back(WebDaemon& d, double from) {
  const auto back = return_from(d.record(), from);
  ASSERT_FALSE(back.empty()) << "no write of " << from;
  EXPECT_EQ(back.back().value, 1500.0);
  std::size_t between = 0;
  for (const auto& w : back) between += (w.value - from) * (w.value - 1500.0) < 0;
  EXPECT_GE(between, 2u) << "a jump from " << from << " to 1500";
  EXPECT_EQ(recording::describe(recording::check_writes("gauges/servo.0", back, {}, servo_rule())), "");
  EXPECT_EQ(recording::describe(recording::check_recording_file(d.record())), "");
}

bool back_live(const json& s) { return s["outputs"][0]["testing"] == false && s["outputs"][0]["device_value"] == 1500.0; }

struct TestModeFixture {
  WebDaemon d;
  WsClient ws;
  bool connected = false;
  explicit TestModeFixture(const std::string& panel = kWebPanel) : d(panel) {}
  // Connected (once), the servo settled at its live 1500.
  ::testing::AssertionResult connect() {
    if (d.port() == 0) return ::testing::AssertionFailure() << d.log();
    if (!settled(d.wait_for(settled))) return ::testing::AssertionFailure() << "not settled\n" << d.log();
    std::string err;
    if (!connected && !(connected = ws.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)))
      return ::testing::AssertionFailure() << err;
    return ::testing::AssertionSuccess();
  }
  // Connected, settled, then driven to `value` in the test mode.
  ::testing::AssertionResult drive(double value) {
    if (auto c = connect(); !c) return c;
    ws.send(R"({"op":"test","output":0,"value":)" + std::to_string(value) + "}");
    const auto s = d.wait_for([&](const json& s) { return s["outputs"][0]["device_value"] == value; });
    if (s["outputs"][0]["device_value"] != value || s["outputs"][0]["testing"] != true)
      return ::testing::AssertionFailure() << "not driven to " << value << ": " << s.dump();
    return ::testing::AssertionSuccess();
  }
};

TEST(WebConsoleTestMode, DrivesWithinTheLimitsAndOnlyForThePageThatHoldsIt) {
  TestModeFixture f;
  ASSERT_TRUE(f.drive(1200));
  f.ws.send(R"({"op":"test","output":0,"value":5000})");  // clamped to the limits
  auto s = f.d.wait_for([](const json& s) { return s["outputs"][0]["device_value"] == 2100.0; });
  EXPECT_EQ(s["outputs"][0]["device_value"], 2100.0);
  // A second console cannot take it, nor end it.
  WsClient other;
  std::string err;
  ASSERT_TRUE(other.connect(f.d.port(), "/ws", {{"Origin", f.d.origin()}}, &err)) << err;
  other.send(R"({"op":"test","output":0,"value":1300})");
  const auto r = reply_to(other, "test");
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["ok"], false);
  other.send(R"({"op":"test_end","output":0})");
  ASSERT_TRUE(reply_to(other, "test_end").is_object());
  s = f.d.snapshot();
  EXPECT_EQ(s["outputs"][0]["testing"], true);
  EXPECT_EQ(s["outputs"][0]["device_value"], 2100.0);
}

// SIGTERM while a page holds an output in the test mode: the stop takes it back from the test
// and slews it to park from where the test left it (not from its live value, and not a jump),
// and the daemon exits 0.
TEST(WebConsoleTestMode, SigtermWhileAPageHoldsATestSlewsFromTheTestValueToPark) {
  TestModeFixture f;
  ASSERT_TRUE(f.drive(1800));
  EXPECT_EQ(f.d.stop(), 0) << f.d.log();
  const auto writes = recorded_writes(f.d.record(), "gauges", "servo.0");
  ASSERT_FALSE(writes.empty());
  EXPECT_EQ(writes.back().second, 1000.0) << "parked at the stop";
  // From the last 1800 (the test value) down to park: every step within the slew.
  std::vector<recording::Write> down;
  for (const auto& [t, v] : writes) {
    if (v == 1800.0) down.clear();
    down.push_back({t, v});
  }
  ASSERT_GE(down.size(), 3u) << "a jump from the test value to park";
  EXPECT_EQ(down.front().value, 1800.0);
  for (const auto& w : down) EXPECT_LE(w.value, 1800.0) << "toward the live 1500 or past the test value";
  // Judged as a park from the test value on: toward park only, never faster than the slew.
  EXPECT_EQ(recording::describe(
                recording::check_writes("gauges/servo.0", down, {{down.front().t + 1e-6, 1e9}}, servo_rule())),
            "");
  EXPECT_EQ(recording::describe(recording::check_recording_file(f.d.record())), "");
}

TEST(WebConsoleTestMode, TheLeaveButtonReturnsToTheLiveValueByTheSlew) {
  TestModeFixture f;
  ASSERT_TRUE(f.drive(1200));
  f.ws.send(R"({"op":"test_end","output":0})");
  EXPECT_TRUE(back_live(f.d.wait_for(back_live)));
  EXPECT_EQ(f.d.stop(), 0);
  expect_slewed_back(f.d, 1200);
}

TEST(WebConsoleTestMode, ClosingThePageReturnsToTheLiveValueByTheSlew) {
  TestModeFixture f;
  ASSERT_TRUE(f.drive(1100));
  f.ws.close();
  EXPECT_TRUE(back_live(f.d.wait_for(back_live)));
  EXPECT_EQ(f.d.stop(), 0);
  expect_slewed_back(f.d, 1100);
}

TEST(WebConsoleTestMode, AnIdleTestReturnsToTheLiveValueByTheSlew) {
  // The idle time shortened to 1 s by the panel's web: { test_idle: 1 } (the rule itself:
  // test_console_test_owners, with made-up times); this only waits for it to happen.
  TestModeFixture f(std::string(kWebPanel) + "web: { test_idle: 1 }\n");
  ASSERT_TRUE(f.drive(1900));
  EXPECT_TRUE(back_live(f.d.wait_for(back_live)));
  EXPECT_FALSE(f.ws.closed());  // the page is still there: the idle time ended it
  EXPECT_NE(f.d.log().find("test mode idle"), std::string::npos) << f.d.log();
  EXPECT_EQ(f.d.stop(), 0);
  expect_slewed_back(f.d, 1900);
}

TEST(WebConsoleTestMode, AReloadEndsTheTestModeAndTheReturnSlews) {
  // SIGHUP while the page holds the servo: the new panel starts from where the servo is and
  // slews back to the live value; the page holds nothing after it (it may test again).
  TestModeFixture f;
  ASSERT_TRUE(f.drive(1250));
  f.d.rewrite_and_reload(kWebPanel);
  ASSERT_TRUE(f.d.wait_for_log("reloaded:")) << f.d.log();
  auto s = f.d.wait_for([](const json& s) { return s.value("reloads", 0) == 1 && back_live(s); });
  EXPECT_TRUE(back_live(s)) << s.dump();
  EXPECT_EQ(s["outputs"][0]["tester"], nullptr);
  EXPECT_EQ(f.d.stop(), 0);
  const auto back = return_from(f.d.record(), 1250);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.back().value, 1500.0);
  std::size_t between = 0;
  for (const auto& w : back) between += (w.value - 1250) * (w.value - 1500.0) < 0;
  EXPECT_GE(between, 2u) << "a jump from 1250 to 1500 across the reload";
  EXPECT_EQ(recording::describe(recording::check_writes("gauges/servo.0", back, {}, servo_rule())), "");
  EXPECT_EQ(recording::describe(recording::check_recording_file(f.d.record())), "");
}

TEST(WebConsoleTestMode, EveryLampLitThenGivenBack) {
  TestModeFixture f;
  ASSERT_TRUE(f.connect());
  f.ws.send(R"({"op":"lamps","on":true})");
  auto s = f.d.wait_for([](const json& s) { return s["outputs"][1]["testing"] == true; });
  EXPECT_EQ(s["outputs"][1]["device_value"], 1.0);
  EXPECT_EQ(s["outputs"][0]["testing"], false);  // the servo is no lamp
  f.ws.send(R"({"op":"lamps","on":false})");
  s = f.d.wait_for([](const json& s) { return s["outputs"][1]["testing"] == false; });
  EXPECT_EQ(s["outputs"][1]["testing"], false);
  EXPECT_EQ(f.d.stop(), 0);
  EXPECT_EQ(recording::describe(recording::check_recording_file(f.d.record())), "");
}

// Messages of the right shape with values of the wrong type are answered with what is valid,
// and the daemon goes on (`"on": 5` used to throw out of the loop and end the daemon with
// SIGABRT: nlohmann's value() converts, and a number is no bool).
TEST(WebConsoleTestMode, MessagesWithValuesOfTheWrongTypeAreRefusedAndTheDaemonGoesOn) {
  TestModeFixture f;
  ASSERT_TRUE(f.connect());
  const std::pair<const char*, const char*> cases[] = {
      {R"({"op":"lamps","on":5})", "lamps takes \"on\": true or false"},
      {R"({"op":"test","output":-1,"value":1200})", "test needs \"output\" and \"value\""},
      {R"({"op":"test","output":0,"value":"1200"})", "test needs \"output\" and \"value\""},
      {R"({"op":"set_zero","output":1.5})", "set_zero needs \"output\""},
      {R"({"op":"test_end","output":null})", "test_end needs \"output\""},
  };
  for (const auto& [text, why] : cases) {
    ASSERT_TRUE(f.ws.send(text)) << text;
    const std::string op = nlohmann::json::parse(text)["op"];
    const auto r = reply_to(f.ws, op);
    ASSERT_TRUE(r.is_object()) << text << "\n" << f.d.log();
    EXPECT_EQ(r["ok"], false) << text;
    EXPECT_EQ(r.value("error", ""), why) << text;
  }
  // Still serving, the servo still live, and it ends as it should.
  ASSERT_TRUE(f.ws.send(R"({"op":"test","output":0,"value":1200})"));
  EXPECT_EQ(reply_to(f.ws, "test").value("ok", false), true);
  EXPECT_EQ(f.d.stop(), 0) << f.d.log();
}

TEST(WebConsoleTestMode, AReturnFromPastTheTableEndSlewsInsteadOfJumping) {
  // The table ends at 2000 us (270 degrees); the user drove the servo to 2100 (within the
  // limits). Leaving the test mode must not jump to 2000: the recording's checker judges
  // every write from 2100 back to the live 1500 against the output's own rate.
  TestModeFixture f;
  ASSERT_TRUE(f.connect());
  WebDaemon& d = f.d;
  WsClient& ws = f.ws;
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
  TestModeFixture f;
  ASSERT_TRUE(f.connect());
  WebDaemon& d = f.d;
  WsClient& ws = f.ws;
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
