// The stepper driver with fake pins: its real worker thread steps in real time; the fake counts
// the pulses and keeps the dir/enable levels. Motors here have a 30 degree range (90 steps,
// homing 99) so each test takes well under a second. Tests of timing run the worker on a
// FakeStepClock and compare the step times with the planner's schedule: no wall-clock
// threshold (the real spacing is measured by the kernel-VM test, tests/kernel).
#include "drivers/stepper/stepper_driver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include <boost/asio/io_context.hpp>
#include <cmath>
#include <functional>

#include "config/yaml_reader.hpp"
#include "core/io/stepper_motion.hpp"
#include "fake_step_dir_pins.hpp"
#include "support/run_loop.hpp"
#include "support/driver_events.hpp"
#include "support/settings_parse.hpp"

namespace pb::stepper {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;

using Recorder = pb::test::DriverRecorder;

StepperSettings settings(const std::string& motor_extra = "", int range = 30) {
  return test::accepted("chip: gpiochip0\nmotors:\n"
      "  asi: { step: 17, dir: 27, enable: 22, preset: x27.168, range: " +
      std::to_string(range) + motor_extra + " }\n", "devices.steppers", parse_stepper_settings);
}

class StepperDriverTest : public ::testing::Test {
 protected:
  std::unique_ptr<StepperDriver> make(const StepperSettings& s) {
    return std::make_unique<StepperDriver>("steppers", s, memory, bench.opener());
  }
  // On a fake clock: the pins record the fake times the worker stepped at.
  std::unique_ptr<StepperDriver> make_on_fake_clock(const StepperSettings& s) {
    bench.clock = clock;
    return std::make_unique<StepperDriver>("steppers", s, memory, bench.opener(), clock);
  }
  // A driver of settings() with the asi motor bound, started.
  std::unique_ptr<StepperDriver> started() {
    auto d = make(settings());
    d->bind_output("asi");
    d->start(loop, events);
    return d;
  }
  // A driver of settings(), started and sent toward `degrees`.
  std::unique_ptr<StepperDriver> started_toward(double degrees) {
    auto d = make(settings());
    d->start(loop, events);
    aim(*d, degrees);
    return d;
  }
  // Motor 0's target, and the flush that ends the loop turn that wrote it.
  static void aim(StepperDriver& d, double degrees) {
    d.write(0, degrees);
    d.flush();
  }
  // Runs the loop (state events) until `done` or 5 s.
  bool until(const std::function<bool()>& done, std::chrono::milliseconds limit = 5000ms) {
    return test::run_loop_until(loop, done, limit, 2ms);
  }
  bool settled(StepperDriver& d) {
    return until([&] {
      auto s = d.status("asi");
      return s && s->homed && s->at_rest;
    });
  }

  boost::asio::io_context loop;
  Recorder events;
  FakeBench bench;
  std::shared_ptr<drivers::DriverMemory> memory = std::make_shared<drivers::DriverMemory>();
  std::shared_ptr<FakeStepClock> clock = std::make_shared<FakeStepClock>();
};

// The step times the pure planner gives a move from rest at `start`, each step taken exactly
// when planned.
std::vector<std::chrono::nanoseconds> planned_steps(const MotorSettings& motor, int from, int to,
                                                    std::chrono::nanoseconds start) {
  StepperMotion m(motor.motion());
  m.set_position(from);
  m.set_target(to);
  std::vector<std::chrono::nanoseconds> out;
  auto now = start;
  for (auto n = m.next_step(now); n.kind == StepperMotion::Kind::step; n = m.next_step(now)) {
    now = std::max(now, n.when);
    m.step_taken(now);
    out.push_back(now);
  }
  return out;
}

std::chrono::nanoseconds shortest_interval(const std::vector<std::chrono::nanoseconds>& times) {
  auto shortest = std::chrono::nanoseconds::max();
  for (std::size_t i = 1; i < times.size(); ++i) shortest = std::min(shortest, times[i] - times[i - 1]);
  return shortest;
}

// 1 / max_speed of the x27.168 preset (1500 steps/s), as the planner rounds it, less 1 ns.
const auto kFastestInterval = std::chrono::nanoseconds(std::llround(1e9 / 1500) - 1);

TEST_F(StepperDriverTest, HomesAtStartWhenNothingIsRememberedThenMovesInDegrees) {
  auto d = make(settings());
  auto ch = d->bind_output("asi");
  ASSERT_TRUE(std::holds_alternative<ChannelId>(ch));
  d->start(loop, events);
  ASSERT_TRUE(settled(*d));
  auto lines = bench.lines("asi");
  EXPECT_EQ(lines->down, 99);  // range 90 + margin 9, toward the stop
  EXPECT_EQ(lines->up, 0);
  EXPECT_EQ(d->status("asi")->position, 0);

  d->write(std::get<ChannelId>(ch), 10.0);
  d->flush();
  ASSERT_TRUE(until([&] { return d->status("asi")->position == 30 && d->status("asi")->at_rest; }));
  EXPECT_EQ(lines->up, 30);
  EXPECT_TRUE(lines->dir_up);
  EXPECT_TRUE(lines->enabled);
  EXPECT_EQ(lines->steps_while_disabled, 0);
  EXPECT_EQ(d->state(), DeviceState::online);
  EXPECT_EQ(d->counters().writes_out, 1u);
  d->stop();
}

// A change set is handed to the stepping thread by flush(), not by write().
TEST_F(StepperDriverTest, NothingMovesBeforeFlush) {
  auto d = make(settings());
  d->start(loop, events);
  ASSERT_TRUE(settled(*d));
  d->write(0, 10.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(d->status("asi")->target, 0);
  EXPECT_EQ(d->counters().writes_out, 0u);
  d->flush();
  ASSERT_TRUE(until([&] { return d->status("asi")->position == 30 && d->status("asi")->at_rest; }));
  d->stop();
}

TEST_F(StepperDriverTest, AReloadKeepsThePositionAndDoesNotHomeAgain) {
  auto lines = bench.lines("asi");
  {
    auto a = started();
    ASSERT_TRUE(settled(*a));
    aim(*a, 20.0);
    a->stop();  // the move finishes inside stop(), then the position is remembered
    EXPECT_EQ(memory->get("steppers/asi"), 60.0);
  }
  EXPECT_EQ(lines->net, -99 + 60);
  const long down_before = lines->down;

  auto b = started();
  auto s = b->status("asi");
  EXPECT_TRUE(s->homed);
  EXPECT_EQ(s->position, 60);
  aim(*b, 10.0);
  ASSERT_TRUE(until([&] { return b->status("asi")->position == 30 && b->status("asi")->at_rest; }));
  EXPECT_EQ(lines->down - down_before, 30);  // exactly the move: no homing run
  b->stop();
  EXPECT_EQ(memory->get("steppers/asi"), 30.0);
}

TEST_F(StepperDriverTest, SetZeroMakesWhereTheNeedleIsZeroWithoutMovingAndAReloadKeepsIt) {
  auto lines = bench.lines("asi");
  {
    auto a = started();
    ASSERT_TRUE(settled(*a));
    aim(*a, 2.0);  // the needle sits on the dial's zero mark 6 steps above the stop
    ASSERT_TRUE(until([&] { return a->status("asi")->position == 6 && a->status("asi")->at_rest; }));
    const long net = lines->net;
    EXPECT_TRUE(a->set_zero(0));
    EXPECT_FALSE(a->set_zero(7));  // no such motor
    auto s = a->status("asi");
    EXPECT_EQ(s->position, 0);
    EXPECT_EQ(s->target, 0);
    EXPECT_TRUE(s->homed);
    EXPECT_EQ(memory->get("steppers/asi"), 0.0);  // remembered at once
    EXPECT_EQ(lines->net, net);                    // nothing moved
    aim(*a, 10.0);  // 30 steps up from the new zero
    ASSERT_TRUE(until([&] { return a->status("asi")->position == 30 && a->status("asi")->at_rest; }));
    EXPECT_EQ(lines->net, net + 30);
    aim(*a, 0.0);
    a->stop();
    EXPECT_EQ(memory->get("steppers/asi"), 0.0);
    EXPECT_EQ(lines->net, net);  // back on the mark, not on the stop
  }
  // The next driver (a reload) starts from the new zero: no homing, 0 is the mark.
  const long down_before = lines->down;
  auto b = started();
  EXPECT_EQ(b->status("asi")->position, 0);
  aim(*b, 1.0);
  ASSERT_TRUE(until([&] { return b->status("asi")->position == 3 && b->status("asi")->at_rest; }));
  EXPECT_EQ(lines->down, down_before);
  b->stop();
}

TEST(StepperContract, OtherFamiliesHaveNoZeroToSet) {
  // The default of the contract: a no-op that says so.
  struct Plain : drivers::Driver {
    drivers::BindResult bind_input(std::string_view) override { return "none"; }
    drivers::BindResult bind_output(std::string_view) override { return drivers::ChannelId(0); }
    void start(boost::asio::io_context&, drivers::DriverEvents&) override {}
    void write(drivers::ChannelId, double) override {}
    void stop() override {}
    drivers::DeviceState state() const override { return drivers::DeviceState::online; }
    drivers::Counters counters() const override { return {}; }
    std::vector<drivers::ChannelInfo> channels() const override { return {}; }
  } plain;
  EXPECT_FALSE(plain.set_zero(0));
}

TEST_F(StepperDriverTest, BacklashSlackIsRememberedToo) {
  auto lines = bench.lines("asi");
  {
    auto a = make(settings(", backlash: 1"));  // 3 steps
    a->start(loop, events);
    ASSERT_TRUE(settled(*a));
    aim(*a, 10.0);
    a->stop();
  }
  EXPECT_EQ(lines->up, 30 + 3);  // the first move up after homing takes up the slack
  auto b = make(settings(", backlash: 1"));
  b->start(loop, events);
  aim(*b, 15.0);
  ASSERT_TRUE(until([&] { return b->status("asi")->position == 45 && b->status("asi")->at_rest; }));
  EXPECT_EQ(lines->up, 33 + 15);  // same direction: no slack again
  b->stop();
}

TEST_F(StepperDriverTest, ALineFailureForgetsThePositionAndHomesWhenBack) {
  memory->put("steppers/asi", 45);
  auto lines = bench.lines("asi");
  auto d = started_toward(25.0);
  ASSERT_TRUE(until([&] { return lines->up > 5; }));
  lines->fail_next_step = true;
  ASSERT_TRUE(until([&] { return d->state() == DeviceState::offline; }));
  EXPECT_FALSE(d->status("asi")->homed);
  // Written while the lines are gone: the latest target is the one it goes to once back.
  aim(*d, 30.0);
  aim(*d, 25.0);
  // Reopened after the backoff, it homes (from wherever it is), then goes on to 25 degrees.
  ASSERT_TRUE(until([&] { return d->state() == DeviceState::online; }));
  ASSERT_TRUE(until([&] { return d->status("asi")->homed && d->status("asi")->position == 75 && d->status("asi")->at_rest; }));
  EXPECT_GE(lines->down, 99);
  EXPECT_GE(d->counters().errors, 1u);
  EXPECT_EQ(d->counters().reconnects, 1u);
  d->stop();
  EXPECT_EQ(memory->get("steppers/asi"), 75.0);
}

TEST_F(StepperDriverTest, StoppedWhileLostRemembersNothing) {
  memory->put("steppers/asi", 45);
  auto lines = bench.lines("asi");
  auto d = started_toward(25.0);
  ASSERT_TRUE(until([&] { return lines->up > 5; }));
  bench.fail_opens = 1000;  // the chip stays away
  lines->fail_next_step = true;
  ASSERT_TRUE(until([&] { return d->state() == DeviceState::offline; }));
  d->stop();
  EXPECT_FALSE(memory->get("steppers/asi"));
}

TEST_F(StepperDriverTest, DestroyedWithoutStopRemembersNothingNew) {
  memory->put("steppers/asi", 45);
  {
    auto d = make(settings());
    d->start(loop, events);
    aim(*d, 5.0);
  }
  EXPECT_EQ(memory->get("steppers/asi"), 45.0);  // untouched: neither stored nor forgotten
}

TEST_F(StepperDriverTest, HomeNeverTrustsZero) {
  auto d = make(settings(", home: never"));
  d->start(loop, events);
  EXPECT_TRUE(d->status("asi")->homed);
  aim(*d, 5.0);
  ASSERT_TRUE(until([&] { return d->status("asi")->position == 15 && d->status("asi")->at_rest; }));
  EXPECT_EQ(bench.lines("asi")->down, 0);
  EXPECT_EQ(bench.lines("asi")->up, 15);
  d->stop();
}

TEST_F(StepperDriverTest, CoilsGoOffAfterIdleOffAndComeBackForTheNextMove) {
  auto d = make_on_fake_clock(settings(", home: never, idle_off: 150ms"));
  d->start(loop, events);
  auto lines = bench.lines("asi");
  aim(*d, 3.0);
  ASSERT_TRUE(until([&] { return lines->up == 9 && !lines->enabled; }));
  {
    std::lock_guard g(lines->times_mutex);
    ASSERT_EQ(lines->times.size(), 9u);
    ASSERT_FALSE(lines->enable_changes.empty());
    // Off when the lines open, on before the first step; off exactly idle_off after the last.
    const auto on = std::find_if(lines->enable_changes.begin(), lines->enable_changes.end(),
                                 [](const auto& c) { return c.second; });
    ASSERT_NE(on, lines->enable_changes.end());
    EXPECT_LE(on->first, lines->times.front());
    EXPECT_FALSE(lines->enable_changes.back().second);
    EXPECT_EQ(lines->enable_changes.back().first - lines->times.back(), 150ms);
  }
  EXPECT_EQ(d->status("asi")->position, 9);
  aim(*d, 4.0);
  ASSERT_TRUE(until([&] { return lines->up == 12; }));
  EXPECT_EQ(lines->steps_while_disabled, 0);
  d->stop();
  EXPECT_FALSE(lines->enabled);  // stop() leaves the coils off
}

TEST_F(StepperDriverTest, ReleaseTurnsCoilsOffAtOnceAndKeepsThePosition) {
  auto d = make(settings(", home: never"));  // no idle_off: coils would stay on
  d->start(loop, events);
  auto lines = bench.lines("asi");
  aim(*d, 2.0);
  ASSERT_TRUE(until([&] { return d->status("asi")->position == 6 && d->status("asi")->at_rest; }));
  ASSERT_TRUE(until([&] { return lines->enabled.load(); }));
  d->release(0);
  ASSERT_TRUE(until([&] { return !lines->enabled; }));
  EXPECT_EQ(d->status("asi")->position, 6);
  aim(*d, 3.0);
  ASSERT_TRUE(until([&] { return d->status("asi")->position == 9; }));
  EXPECT_EQ(lines->steps_while_disabled, 0);
  d->stop();
  EXPECT_EQ(memory->get("steppers/asi"), 9.0);
}

TEST_F(StepperDriverTest, WritesAreClampedToTheRangeAndNonNumbersCounted) {
  auto d = make(settings(", home: never"));
  d->start(loop, events);
  aim(*d, 1000.0);
  d->write(0, std::nan(""));
  d->flush();
  ASSERT_TRUE(until([&] { return d->status("asi")->position == 90 && d->status("asi")->at_rest; }));
  EXPECT_EQ(d->counters().errors, 1u);
  d->stop();
}

TEST_F(StepperDriverTest, OfflineWhileTheLinesCannotBeOpenedThenOnline) {
  bench.fail_opens = 1;
  auto d = make(settings(", home: never"));
  d->start(loop, events);
  ASSERT_TRUE(until([&] { return events.states.size() >= 2; }));  // delivered on the loop
  EXPECT_EQ(d->state(), DeviceState::online);
  EXPECT_EQ(events.states[0].first, DeviceState::offline);
  EXPECT_NE(events.states[0].second.find("device 'steppers'"), std::string::npos) << events.states[0].second;
  EXPECT_NE(events.states[0].second.find("gpiochip9"), std::string::npos) << events.states[0].second;
  EXPECT_EQ(events.states[1].first, DeviceState::online);
  d->stop();
  EXPECT_EQ(events.states.back().first, DeviceState::offline);
}

TEST_F(StepperDriverTest, TwoMotorsOfOneDeviceStepTogether) {
  auto d = make(test::accepted("chip: gpiochip0\nmotors:\n"
                               "  asi: { step: 1, dir: 2, preset: x27.168, range: 30, home: never }\n"
                               "  rpm: { step: 3, dir: 4, preset: x27.168, range: 60, home: never }\n",
                               "devices.steppers", parse_stepper_settings));
  const auto asi = std::get<ChannelId>(d->bind_output("asi"));
  const auto rpm = std::get<ChannelId>(d->bind_output("rpm"));
  d->start(loop, events);
  d->write(asi, 30.0);  // one change set: both motors start together
  d->write(rpm, 60.0);
  d->flush();
  ASSERT_TRUE(until([&] { return d->status("asi")->position == 90 && d->status("rpm")->position == 180; }));
  EXPECT_EQ(bench.lines("asi")->up, 90);
  EXPECT_EQ(bench.lines("rpm")->up, 180);
  // Interleaved, not one after the other: rpm's first step comes before asi's last.
  EXPECT_LT(bench.lines("rpm")->times.front(), bench.lines("asi")->times.back());
  d->stop();
}

TEST_F(StepperDriverTest, StepsAreTakenAtThePlannedTimesNeverFasterThanMaxSpeed) {
  // 600 steps of a full-size X27.168: 250 accelerating to 1500 steps/s, 100 cruising, 250
  // braking. Each interval is 1 / (the speed its step reaches), so first to last step takes
  // 692.7 ms, a little under the continuous 2 * 1500 / 4500 + 100 / 1500 = 733 ms.
  const auto s = settings(", home: never", 315);
  auto d = make_on_fake_clock(s);
  d->start(loop, events);
  aim(*d, 200.0);
  ASSERT_TRUE(until([&] { return d->status("asi")->position == 600 && d->status("asi")->at_rest; }));
  d->stop();  // before taking the pins' mutex: stop() turns the coils off through them
  auto lines = bench.lines("asi");
  std::lock_guard g(lines->times_mutex);
  ASSERT_EQ(lines->times.size(), 600u);
  EXPECT_EQ(lines->times, planned_steps(s.motors[0], 0, 600, lines->times.front()));
  EXPECT_GE(shortest_interval(lines->times), kFastestInterval);
  EXPECT_GT(lines->times.back() - lines->times.front(), 690ms);
  EXPECT_LT(lines->times.back() - lines->times.front(), 695ms);
}

TEST_F(StepperDriverTest, LateWakeUpsDelayTheFollowingStepsAndNeverSqueezeThemTogether) {
  // Every 7th sleep ends 2 ms late (three step intervals at full speed): the next interval counts
  // from the late step, so the move takes longer and no two steps come closer than at max speed.
  const auto s = settings(", home: never", 315);
  int sleeps = 0;
  clock->late = [&sleeps](std::chrono::nanoseconds) { return ++sleeps % 7 == 0 ? 2ms : 0ms; };
  auto d = make_on_fake_clock(s);
  d->start(loop, events);
  aim(*d, 200.0);
  ASSERT_TRUE(until([&] { return d->status("asi")->position == 600 && d->status("asi")->at_rest; }));
  d->stop();
  auto lines = bench.lines("asi");
  std::lock_guard g(lines->times_mutex);
  ASSERT_EQ(lines->times.size(), 600u);
  EXPECT_GT(sleeps, 7 * 80);  // the lateness did hit (nearly every step sleeps)
  EXPECT_GE(shortest_interval(lines->times), kFastestInterval);
  const auto on_time = planned_steps(s.motors[0], 0, 600, lines->times.front());
  EXPECT_GT(lines->times.back() - lines->times.front(), on_time.back() - on_time.front() + 100ms);
}

// A flood of targets (20,000 change sets, each somewhere else in the range, handed over while
// the motor moves): every one re-plans from where the motor is, none squeezes two steps closer
// than max speed allows, no step is taken with the coils off, and the motor ends exactly on the
// last target.
TEST_F(StepperDriverTest, AFloodOfTargetsNeverBeatsMaxSpeedAndEndsOnTheLast) {
  const auto s = settings(", home: never", 315);
  auto d = make_on_fake_clock(s);
  d->start(loop, events);
  std::uint32_t x = 12345;
  for (int i = 0; i < 20000; ++i) {
    x = x * 1664525u + 1013904223u;  // a fixed pseudo-random walk over 0..200 degrees
    d->write(0, double(x >> 8) / double(1u << 24) * 200.0);
    d->flush();
  }
  aim(*d, 100.0);  // 300 steps
  ASSERT_TRUE(until([&] { return d->status("asi")->position == 300 && d->status("asi")->at_rest; }));
  d->stop();
  auto lines = bench.lines("asi");
  EXPECT_EQ(lines->net.load(), 300);
  EXPECT_EQ(lines->steps_while_disabled.load(), 0);
  std::lock_guard g(lines->times_mutex);
  ASSERT_GE(lines->times.size(), 300u);
  EXPECT_GE(shortest_interval(lines->times), kFastestInterval);
}

TEST_F(StepperDriverTest, BindErrorsNameTheDeviceAndTheMotors) {
  auto d = make(settings());
  auto in = d->bind_input("asi");
  ASSERT_TRUE(std::holds_alternative<std::string>(in));
  EXPECT_NE(std::get<std::string>(in).find("outputs"), std::string::npos) << std::get<std::string>(in);
  auto out = d->bind_output("as");
  ASSERT_TRUE(std::holds_alternative<std::string>(out));
  EXPECT_NE(std::get<std::string>(out).find("device 'steppers'"), std::string::npos);
  EXPECT_NE(std::get<std::string>(out).find("did you mean 'asi'"), std::string::npos) << std::get<std::string>(out);
  ASSERT_EQ(d->channels().size(), 1u);
  EXPECT_EQ(d->channels()[0].name, "asi");
  EXPECT_NE(d->channels()[0].detail.find("90 steps"), std::string::npos) << d->channels()[0].detail;
}

}  // namespace
}  // namespace pb::stepper
