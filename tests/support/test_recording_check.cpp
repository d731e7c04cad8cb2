// The checker itself: it must catch every kind of violation it names, and pass what holds.
#include "support/recording_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace pb::recording {
namespace {

const char* kHeader = R"({"t":0.000000,"output":"g/servo.0","park":1000,"rate":100,"deps":["sim/rpm"]})";
const char* kHeaderNoPark = R"({"t":0.000000,"output":"g/servo.0","park":null,"rate":null,"deps":["sim/rpm"]})";
std::string fresh(double t, const char* state = "fresh") {
  return R"({"t":)" + std::to_string(t) + R"(,"dataref":"sim/rpm","freshness":")" + state + "\"}";
}
std::string write(double t, double v) {
  return R"({"t":)" + std::to_string(t) + R"(,"device":"g","channel":"servo.0","value":)" + std::to_string(v) + "}";
}

TEST(RecordingCheck, ParkUntilMeasuredThenSlewPasses) {
  std::vector<std::string> lines = {kHeader, write(0, 1000), fresh(0.1), write(0.2, 1010), write(0.3, 1020),
                                    fresh(0.4, "stale"), write(0.5, 1010), write(0.6, 1000)};
  EXPECT_EQ(describe(check_recording(lines)), "");
}

TEST(RecordingCheck, AValueBeforeTheFirstMeasurementIsCaught) {
  std::vector<std::string> lines = {kHeader, write(0, 1500)};
  auto p = check_recording(lines);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("before what it reads was measured"), std::string::npos) << p[0];
}

TEST(RecordingCheck, AStepBeyondTheSlewIsCaught) {
  std::vector<std::string> lines = {kHeader, write(0, 1000), fresh(0.1), write(0.2, 1100)};  // 100 in 0.2 s at 100/s
  auto p = check_recording(lines);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("more than the slew allows"), std::string::npos) << p[0];
}

TEST(RecordingCheck, TimeSlackForgivesStampsBunchedByTheLoopButNotAJump) {
  // 10 units in 0.05 s at 100/s: 5 allowed, 5.2 with the default 2 ms; 7 with 20 ms of slack.
  std::vector<std::string> bunched = {kHeader, write(0, 1000), fresh(0.1), write(0.2, 1000), write(0.25, 1006)};
  EXPECT_EQ(check_recording(bunched).size(), 1u);
  EXPECT_EQ(describe(check_recording(bunched, 0.02)), "");
  std::vector<std::string> jump = {kHeader, write(0, 1000), fresh(0.1), write(0.2, 1000), write(0.25, 1050)};
  EXPECT_EQ(check_recording(jump, 0.02).size(), 1u);
}

TEST(RecordingCheck, MovingAwayFromParkWhileStaleIsCaught) {
  std::vector<std::string> lines = {kHeader, write(0, 1000), fresh(0.1), write(1, 1050), fresh(1.1, "stale"),
                                    write(1.2, 1060)};
  auto p = check_recording(lines);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("away from park"), std::string::npos) << p[0];
}

TEST(RecordingCheck, AnOutputWithNoParkMustNotWriteWhileUnknown) {
  std::vector<std::string> lines = {kHeaderNoPark, write(0, 0)};
  auto p = check_recording(lines);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("should hold"), std::string::npos) << p[0];
  EXPECT_EQ(describe(check_recording({kHeaderNoPark, fresh(0.1), write(0.2, 42)})), "");
  // Held after an outage: its last value again is no movement; another value is.
  EXPECT_EQ(describe(check_recording({kHeaderNoPark, fresh(0.1), write(0.2, 42), fresh(0.3, "stale"), write(0.4, 42)})),
            "");
  EXPECT_EQ(check_recording({kHeaderNoPark, fresh(0.1), write(0.2, 42), fresh(0.3, "stale"), write(0.4, 43)}).size(), 1u);
}

TEST(RecordingCheck, AfterAStopEveryWriteMovesTowardPark) {
  std::vector<std::string> ok = {kHeader, fresh(0), write(0, 1000), write(1, 1050), R"({"t":1.5,"stop":2})",
                                 write(1.6, 1040), write(2.1, 1000)};
  EXPECT_EQ(describe(check_recording(ok)), "");
  std::vector<std::string> bad = {kHeader, fresh(0), write(0, 1000), write(1, 1050), R"({"t":1.5,"stop":2})",
                                  write(1.6, 1055)};
  EXPECT_EQ(check_recording(bad).size(), 1u);
}

TEST(RecordingCheck, AReloadStartsWithEverythingUnknownAgain) {
  std::vector<std::string> lines = {kHeader, fresh(0), write(0.1, 1000), write(0.5, 1040),
                                    R"({"t":1.000000,"output":"g/servo.0","park":1000,"rate":100,"deps":["sim/rpm"]})",
                                    write(1.1, 1045)};  // the new runtime wrote before it measured anything
  EXPECT_EQ(check_recording(lines).size(), 1u);
}

// A reload hands the output over: its first write may repeat the position it took over while
// nothing is fresh yet (the daemon keeps still rather than flicker to park); another value, a
// second write, or the same value after a device outage without a reload is still caught.
TEST(RecordingCheck, AReloadMayRewriteThePositionItTookOverButNothingElse) {
  const char* kNoSlew = R"({"t":0.000000,"output":"g/servo.0","park":1000,"rate":null,"deps":["sim/rpm"]})";
  const std::string reload = R"({"t":5.000000,"output":"g/servo.0","park":1000,"rate":null,"deps":["sim/rpm"]})";
  std::vector<std::string> kept = {kNoSlew, write(0, 1000), fresh(0.1), write(0.2, 1420), reload, write(5.0, 1420),
                                   fresh(5.1), write(5.2, 1430)};
  EXPECT_EQ(describe(check_recording(kept)), "");
  std::vector<std::string> other = {kNoSlew, write(0, 1000), fresh(0.1), write(0.2, 1420), reload, write(5.0, 1500)};
  EXPECT_EQ(check_recording(other).size(), 1u) << "a new value before anything is measured";
  std::vector<std::string> twice = {kNoSlew, write(0, 1000), fresh(0.1), write(0.2, 1420), reload, write(5.0, 1420),
                                    write(5.1, 1420)};
  EXPECT_EQ(check_recording(twice).size(), 1u) << "only the takeover's first write";
  std::vector<std::string> outage = {kNoSlew, write(0, 1000), fresh(0.1), write(0.2, 1420), fresh(0.3, "stale"),
                                     write(0.4, 1420)};
  EXPECT_EQ(check_recording(outage).size(), 1u) << "an outage without a reload parks";
}

TEST(RecordingCheck, ExternalSpansWithAGraceForTheDaemonToNotice) {
  OutputRule rule;
  rule.park = 0;
  rule.grace = 0.2;
  std::vector<Write> writes = {{0, 0}, {1, 5}, {2.1, 5}, {2.5, 0}, {3.5, 6}};
  std::vector<Span> spans = {{0, 0.5}, {2.0, 3.0}};
  EXPECT_EQ(describe(check_writes("modbus/hr.10", writes, spans, rule)), "");
  writes.push_back({2.9, 7});  // well inside the outage: a value nobody measured
  std::sort(writes.begin(), writes.end(), [](const Write& a, const Write& b) { return a.t < b.t; });
  EXPECT_EQ(check_writes("modbus/hr.10", writes, spans, rule).size(), 1u);
}

TEST(RecordingCheck, TimesFromOutsideJudgeTheParkWindowsButNotTheStepSize) {
  OutputRule rule;
  rule.park = 0;
  rule.rate = 100;
  // Two writes bunched by the receiver (1 ms apart, 50 units): too steep on these times.
  const std::vector<Write> bunched = {{0, 0}, {1.0, 50}, {1.001, 100}};
  const std::vector<Span> start = {{0, 0.5}};
  EXPECT_EQ(check_writes("modbus/hr.20", bunched, start, rule).size(), 1u);
  rule.times_from_outside = true;
  EXPECT_EQ(describe(check_writes("modbus/hr.20", bunched, start, rule)), "");
  // Still judged: moving away from park while not fresh.
  EXPECT_EQ(check_writes("modbus/hr.20", {{0, 0}, {0.2, 40}}, start, rule).size(), 1u);
}

std::string test_mode(double t, bool on) {
  return R"({"t":)" + std::to_string(t) + R"(,"test":"g/servo.0","on":)" + (on ? "true" : "false") + "}";
}

TEST(RecordingCheck, TheTestModesMovesAreTheUsersButItsReturnMustSlew) {
  std::vector<std::string> ok = {kHeader, write(0, 1000), fresh(0.1), write(0.2, 1010), test_mode(0.3, true),
                                 write(0.3, 1500), write(0.4, 1200), test_mode(0.5, false), write(0.6, 1190),
                                 write(0.7, 1180)};
  EXPECT_EQ(describe(check_recording(ok)), "");
  std::vector<std::string> jump = {kHeader, write(0, 1000), fresh(0.1), test_mode(0.3, true), write(0.3, 1500),
                                   test_mode(0.5, false), write(0.6, 1010)};  // straight back
  auto p = check_recording(jump);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("from 1500 to 1010"), std::string::npos) << p[0];
}

TEST(RecordingCheck, AReloadEndsTheTestModeAndItsReturnIsJudged) {
  // A reload during the test mode: the new runtime's header ends it (no "on": false line).
  std::vector<std::string> jump = {kHeader, write(0, 1000), fresh(0.1), test_mode(0.3, true), write(0.3, 1500),
                                   R"({"t":0.5,"output":"g/servo.0","park":1000,"rate":100,"deps":["sim/rpm"]})",
                                   fresh(0.55), write(0.6, 1010)};
  auto p = check_recording(jump);
  ASSERT_EQ(p.size(), 1u) << describe(p);
  EXPECT_NE(p[0].find("from 1500 to 1010"), std::string::npos) << p[0];
}

TEST(RecordingCheck, ABrokenLineIsReported) {
  auto p = check_recording({"{not json"});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("line 1"), std::string::npos);
}

}  // namespace
}  // namespace pb::recording
