// Runs INSIDE the test VM (tests/kernel/runvm.sh), against the real kernel GPIO stack: a
// gpio-sim chip made through configfs stands in for the step/dir driver board; the stepper
// driver requests its lines through libgpiod and steps them from its worker thread. gpio-sim
// output lines cannot be watched for edges, so pulses are counted in the unit tests (fake
// pins); here the dir and enable levels are read back from the sim's `value` files and the
// driver's own position and step counters say it reached its target.
#include <boost/asio/io_context.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <gtest/gtest.h>
#include <variant>

#include "config/yaml_reader.hpp"
#include "drivers/stepper/stepper_driver.hpp"
#include "gpio_sim_chip.hpp"
#include "support/run_loop.hpp"
#include "support/driver_events.hpp"
#include "support/settings_parse.hpp"

namespace pb::stepper {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;
namespace fs = std::filesystem;

constexpr const char* kLabel = "pb-vm-stepper";
constexpr unsigned kStep = 0, kDir = 1, kEnable = 2, kStep2 = 4, kDir2 = 5, kEnable2 = 6;

// An 8-line gpio-sim chip standing in for the step/dir driver boards.
class SimChip : public test::GpioSimChip {
 public:
  SimChip() : GpioSimChip("pbstepper", kLabel, 8) {}
};

using Recorder = pb::test::DriverRecorder;

StepperSettings settings(const std::string& chip, const std::string& motors) {
  return test::accepted("chip: " + chip + "\nmotors:\n" + motors, "devices.steppers", parse_stepper_settings);
}

// 30 degrees of a X27.168: 90 steps, homing 99.
const std::string kAsi = "  asi: { step: 0, dir: 1, enable: 2, preset: x27.168, range: 30, idle_off: 1500ms }\n";

class StepperSimTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    test::require_gpio_sim();
  }
  bool until(const std::function<bool()>& done, std::chrono::milliseconds limit = 20s) {
    return test::run_loop_until(loop, done, limit, 5ms);
  }
  bool arrived(StepperDriver& d, const std::string& motor, int position) {
    return until([&] {
      auto s = d.status(motor);
      return s && s->homed && s->at_rest && s->position == position;
    });
  }

  SimChip sim;
  boost::asio::io_context loop;
  Recorder events;
  std::shared_ptr<drivers::DriverMemory> memory = std::make_shared<drivers::DriverMemory>();
};

TEST_F(StepperSimTest, HomesMovesAndTheLinesReadBackThenCoilsGoOff) {
  StepperDriver d("steppers", settings(kLabel, kAsi), memory);  // the chip by its label
  const auto asi = std::get<ChannelId>(d.bind_output("asi"));
  d.start(loop, events);
  ASSERT_TRUE(until([&] { return d.state() == DeviceState::online; }))
      << (events.states.empty() ? "no state" : events.states.back().second);
  ASSERT_TRUE(arrived(d, "asi", 0));
  EXPECT_EQ(d.status("asi")->steps, 99u);
  EXPECT_EQ(sim.value(kDir), 0);     // homing ran toward zero
  EXPECT_EQ(sim.value(kEnable), 1);  // coils on for idle_off after the last step
  EXPECT_EQ(sim.value(kStep), 0);    // every pulse ended low

  d.write(asi, 10.0);
  d.flush();
  ASSERT_TRUE(arrived(d, "asi", 30));
  EXPECT_EQ(d.status("asi")->steps, 99u + 30u);
  EXPECT_EQ(sim.value(kDir), 1);
  EXPECT_EQ(sim.value(kEnable), 1);
  EXPECT_EQ(sim.value(kStep), 0);
  const auto arrived_at = std::chrono::steady_clock::now();

  ASSERT_TRUE(until([&] { return sim.value(kEnable) == 0; }, 10s)) << "coils never went off";
  // The exact idle_off is checked on a fake clock (tests/drivers/stepper); here the real delay
  // is only reported: a busy machine stretches what a test thread observes either way.
  const auto off_after = std::chrono::steady_clock::now() - arrived_at;
  std::cout << "[ measured ] coils off " << std::chrono::duration<double, std::milli>(off_after).count()
            << " ms after the test saw the needle arrive (idle_off 1500 ms)\n";
  EXPECT_FALSE(d.status("asi")->coils_on);
  EXPECT_EQ(d.status("asi")->position, 30);
  d.stop();
  EXPECT_EQ(memory->get("steppers/asi"), 30.0);
}

TEST_F(StepperSimTest, ReverseAndActiveLowEnableDriveTheLinesInverted) {
  StepperDriver d("steppers",
                  settings(sim.chip(), "  rpm: { step: 4, dir: 5, enable: 6, enable_active: low, reverse: true,\n"
                                       "         preset: x27.168, range: 30, home: never }\n"),
                  memory);
  const auto rpm = std::get<ChannelId>(d.bind_output("rpm"));
  d.start(loop, events);
  ASSERT_TRUE(until([&] { return d.state() == DeviceState::online; }));
  EXPECT_EQ(sim.value(kEnable2), 1);  // coils off = high for an active-low enable
  d.write(rpm, 5.0);
  d.flush();
  ASSERT_TRUE(arrived(d, "rpm", 15));
  EXPECT_EQ(d.status("rpm")->steps, 15u);  // home: never: no homing run
  EXPECT_EQ(sim.value(kDir2), 0);          // up, reversed
  EXPECT_EQ(sim.value(kEnable2), 0);       // coils on
  d.release(rpm);
  ASSERT_TRUE(until([&] { return sim.value(kEnable2) == 1; }, 10s)) << "release did not turn the coils off";
  EXPECT_EQ(d.status("rpm")->position, 15);
  EXPECT_EQ(sim.value(kStep2), 0);
  d.stop();
}

TEST_F(StepperSimTest, AReloadOnTheSameLinesDoesNotHomeAgain) {
  {
    StepperDriver a("steppers", settings(sim.chip(), kAsi), memory);
    a.bind_output("asi");
    a.start(loop, events);
    ASSERT_TRUE(arrived(a, "asi", 0));
    a.write(0, 20.0);
    a.flush();
    a.stop();  // finishes the move, frees the lines, remembers 60
  }
  ASSERT_EQ(memory->get("steppers/asi"), 60.0);
  StepperDriver b("steppers", settings(sim.chip(), kAsi), memory);  // requests the same lines again
  b.bind_output("asi");
  b.start(loop, events);
  ASSERT_TRUE(until([&] { return b.state() == DeviceState::online; }))
      << (events.states.empty() ? "no state" : events.states.back().second);
  b.write(0, 25.0);
  b.flush();
  ASSERT_TRUE(arrived(b, "asi", 75));
  EXPECT_EQ(b.status("asi")->steps, 15u);  // only the move
  EXPECT_EQ(sim.value(kDir), 1);
  b.stop();
  EXPECT_EQ(memory->get("steppers/asi"), 75.0);
}

TEST_F(StepperSimTest, AMissingChipIsOfflineWithItsName) {
  StepperDriver d("steppers", settings("gpiochip77", kAsi), memory);
  d.start(loop, events);
  ASSERT_TRUE(until([&] { return !events.states.empty(); }));
  EXPECT_EQ(events.states[0].first, DeviceState::offline);
  EXPECT_NE(events.states[0].second.find("gpiochip77"), std::string::npos) << events.states[0].second;
  d.stop();
  EXPECT_FALSE(memory->get("steppers/asi"));  // never homed: nothing to remember
}

}  // namespace
}  // namespace pb::stepper
