// Runs INSIDE the test VM (tests/kernel/runvm.sh), against the real kernel GPIO stack: a
// gpio-sim chip made through configfs, the gpio driver's line requests and event fds, and the
// sim's sysfs files to set the lines' pulls (what a switch would do) and read what the driver
// drives. Encoder edges go through the core's real EncoderInput.
#include <unistd.h>

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <map>
#include <thread>
#include <variant>

#include "config/yaml_reader.hpp"
#include "drivers/gpio/gpio_chip.hpp"
#include "gpio_sim_chip.hpp"
#include "drivers/gpio/gpio_driver.hpp"
#include "io/encoder_input.hpp"
#include "support/run_loop.hpp"
#include "support/settings_parse.hpp"

namespace pb::gpio {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;
namespace fs = std::filesystem;

constexpr const char* kLabel = "pb-vm-sim";

using test::read_sys;
using test::write_sys;

// The driver test's chip: kLines lines, some named.
class SimChip : public test::GpioSimChip {
 public:
  SimChip(unsigned lines, const std::map<unsigned, std::string>& names) : GpioSimChip("pbchip", kLabel, lines, names) {}
};

struct Recorder : drivers::DriverEvents {
  struct Sample {
    ChannelId channel;
    double value;
    drivers::Clock::time_point t;
  };
  std::vector<Sample> samples;
  std::vector<std::pair<DeviceState, std::string>> states;
  void on_sample(ChannelId c, double v, drivers::Clock::time_point t) override { samples.push_back({c, v, t}); }
  void on_state(DeviceState s, std::string_view reason) override { states.emplace_back(s, std::string(reason)); }
  std::vector<double> of(ChannelId c) const {
    std::vector<double> out;
    for (const auto& s : samples)
      if (s.channel == c) out.push_back(s.value);
    return out;
  }
};

// Bounded so a broken kernel fails the test instead of hanging it.
bool run_until(boost::asio::io_context& loop, const std::function<bool()>& done, std::chrono::milliseconds limit = 10s) {
  return test::run_loop_until(loop, done, limit, 2ms);
}
void run_for(boost::asio::io_context& loop, std::chrono::milliseconds d) {
  loop.restart();
  loop.run_for(d);
}

// Lines of the sim chip.
enum : unsigned {
  kGear = 0,    // active-low switch with the driver's pull-up
  kFlaps = 1,   // active-high switch, pull set by the test
  kEncA = 2,    // named ENC_A, bound by name
  kEncB = 3,
  kBouncy = 4,  // a switch with a long debounce
  kRow0 = 5,    // matrix rows 5, 6, 7; columns 8, 9, 10
  kCol0 = 8,
  kLamp = 11,
  kWarn = 12,   // active-low output
  kLines = 16
};

GpioSettings settings(const std::string& chip) {
  const std::string yaml = "chip: " + chip +
                           "\n"
                           "debounce: 5ms\n"
                           "reconnect: { first_ms: 50, max_ms: 200 }\n"
                           "inputs:\n"
                           "  gear:   { line: 0, bias: pull-up, active_low: true }\n"
                           "  flaps:  1\n"
                           "  enc.a:  { line: ENC_A, debounce: 0 }\n"
                           "  enc.b:  { line: 3, debounce: 0 }\n"
                           "  bouncy: { line: 4, debounce: 150ms }\n"
                           "matrix:\n"
                           "  keys: { rows: [5, 6, 7], columns: [8, 9, 10], scan_hz: 10, active_low: true, debounce: 60ms,\n"
                           "          idle_rows: driven }\n"
                           "outputs:\n"
                           "  lamp: 11\n"
                           "  warn: { line: 12, active_low: true }\n";
  return test::accepted(yaml, "devices.pi", parse_gpio_settings);
}

ChannelId in(GpioDriver& d, const std::string& ch) {
  auto r = d.bind_input(ch);
  EXPECT_TRUE(std::holds_alternative<ChannelId>(r)) << std::get<std::string>(r);
  return std::get<ChannelId>(r);
}
ChannelId out(GpioDriver& d, const std::string& ch) {
  auto r = d.bind_output(ch);
  EXPECT_TRUE(std::holds_alternative<ChannelId>(r)) << std::get<std::string>(r);
  return std::get<ChannelId>(r);
}

class GpioSimTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { test::require_gpio_sim(); }
  void SetUp() override {
    sim_ = std::make_unique<SimChip>(kLines, std::map<unsigned, std::string>{{kEncA, "ENC_A"}, {kEncB, "ENC_B"}});
    sim_->pull(kFlaps, true);  // the flaps switch is on before the driver starts
  }
  std::unique_ptr<SimChip> sim_;
  boost::asio::io_context loop_;
  Recorder rec_;
};

TEST_F(GpioSimTest, StartStateThenPullChangesAreSamples) {
  GpioDriver d("pi", settings(kLabel));  // the chip by its label
  const auto gear = in(d, "gear"), flaps = in(d, "flaps");
  d.start(loop_, rec_);
  ASSERT_EQ(d.state(), DeviceState::online) << (rec_.states.empty() ? "" : rec_.states.back().second);
  // Delivered by start() itself: gear pulled up and active low reads 0, flaps pulled up reads 1.
  EXPECT_EQ(rec_.of(gear), std::vector<double>{0});
  EXPECT_EQ(rec_.of(flaps), std::vector<double>{1});
  sim_->pull(kGear, false);  // the switch closes to ground: active
  ASSERT_TRUE(run_until(loop_, [&] { return rec_.of(gear).size() == 2; }));
  EXPECT_EQ(rec_.of(gear).back(), 1);
  sim_->pull(kFlaps, false);
  ASSERT_TRUE(run_until(loop_, [&] { return rec_.of(flaps).size() == 2; }));
  EXPECT_EQ(rec_.of(flaps).back(), 0);
  run_for(loop_, 100ms);  // the test's subject: no repeat follows in that time
  EXPECT_EQ(rec_.of(gear).size(), 2u);  // one sample per change, no repeats
  EXPECT_EQ(rec_.of(flaps).size(), 2u);
  d.stop();
}

TEST_F(GpioSimTest, BounceShorterThanTheDebounceIsOneChange) {
  GpioDriver d("pi", settings(sim_->chip()));  // the chip by its name
  const auto bouncy = in(d, "bouncy");
  d.start(loop_, rec_);
  ASSERT_EQ(rec_.of(bouncy), std::vector<double>{0});
  // Contact bounce within the 150 ms window, ending closed.
  for (bool up : {true, false, true, false, true}) sim_->pull(kBouncy, up);
  ASSERT_TRUE(run_until(loop_, [&] { return rec_.of(bouncy).size() >= 2; })) << "the bounce ended closed";
  run_for(loop_, 400ms);  // the test's subject: one change, nothing after it
  EXPECT_EQ(rec_.of(bouncy), (std::vector<double>{0, 1}));
  // A bounce that ends where it began yields nothing.
  for (bool up : {false, true}) sim_->pull(kBouncy, up);
  run_for(loop_, 400ms);  // the test's subject: nothing in that time
  EXPECT_EQ(rec_.of(bouncy), (std::vector<double>{0, 1}));
  d.stop();
}

// More edges than the kernel keeps per line (16) while the loop is not reading: it drops the
// newer ones, so the events end on a level the line has left. 101 pull changes from up (fall,
// rise, ...): the 16th kept edge is a rise, the line ends down. The switch ends where the line
// is; reading only the events it stayed on for ever.
TEST_F(GpioSimTest, AnEdgeStormPastTheKernelsBufferEndsOnTheLinesLevel) {
  GpioDriver d("pi", settings(sim_->chip()));
  const auto flaps = in(d, "flaps");
  d.start(loop_, rec_);
  ASSERT_EQ(rec_.of(flaps), std::vector<double>{1});
  for (int k = 0; k < 101; ++k) sim_->pull(kFlaps, k % 2 == 1);
  ASSERT_TRUE(run_until(loop_, [&] { return rec_.of(flaps).size() >= 2; }));
  run_for(loop_, 300ms);  // the test's subject: it ends there, nothing follows
  EXPECT_EQ(rec_.of(flaps), (std::vector<double>{1, 0})) << "ends down, as the line";
  // And back up, one edge: followed as ever.
  sim_->pull(kFlaps, true);
  ASSERT_TRUE(run_until(loop_, [&] { return rec_.of(flaps).size() == 3; }));
  EXPECT_EQ(rec_.of(flaps).back(), 1);
  d.stop();
}

TEST_F(GpioSimTest, EncoderEdgesCountRightThroughTheCoreEncoder) {
  GpioDriver d("pi", settings("/dev/" + sim_->chip()));  // the chip by its path
  const auto a = in(d, "enc.a"), b = in(d, "enc.b");
  EncoderInput enc(EncoderParams{});  // 4 transitions per detent
  const auto epoch = std::chrono::steady_clock::now();
  std::size_t fed = 0;
  const auto feed = [&] {
    for (; fed < rec_.samples.size(); ++fed) {
      const auto& s = rec_.samples[fed];
      const double t = std::chrono::duration<double>(s.t - epoch).count();
      if (s.channel == a) enc.on_line(0, s.value >= 0.5, t);
      if (s.channel == b) enc.on_line(1, s.value >= 0.5, t);
    }
  };
  d.start(loop_, rec_);
  feed();  // the start state: both lines low, the rest state
  ASSERT_EQ(fed, 2u);
  // One step of a line: set its pull and wait for the driver's sample (the kernel's v1 events
  // read the level in a thread, so a test that toggles faster than that would race it).
  const auto step = [&](unsigned line, bool level) {
    const auto before = rec_.samples.size();
    sim_->pull(line, level);
    ASSERT_TRUE(run_until(loop_, [&] { return rec_.samples.size() > before; })) << "no edge from line " << line;
    feed();
  };
  const auto up = [&] { step(kEncB, true), step(kEncA, true), step(kEncB, false), step(kEncA, false); };
  const auto down = [&] { step(kEncA, true), step(kEncB, true), step(kEncA, false), step(kEncB, false); };
  for (int i = 0; i < 3; ++i) up();
  EXPECT_EQ(enc.detents(), 3);
  for (int i = 0; i < 2; ++i) down();
  EXPECT_EQ(enc.detents(), 1);
  // With bounce: b chatters at the first edge, a at the third; still one detent up.
  step(kEncB, true), step(kEncB, false), step(kEncB, true);
  step(kEncA, true), step(kEncB, false), step(kEncA, false), step(kEncA, true), step(kEncA, false);
  EXPECT_EQ(enc.detents(), 2);
  // And one down with a chattering b.
  step(kEncA, true), step(kEncB, true), step(kEncB, false), step(kEncB, true), step(kEncA, false), step(kEncB, false);
  EXPECT_EQ(enc.detents(), 1);
  EXPECT_EQ(enc.invalid_transitions(), 0u);
  // Timestamps are the kernel's, in order, on steady_clock (close to now, not the epoch).
  for (std::size_t i = 1; i < rec_.samples.size(); ++i) EXPECT_LE(rec_.samples[i - 1].t, rec_.samples[i].t);
  EXPECT_LT(std::chrono::steady_clock::now() - rec_.samples.back().t, 10s);
  d.stop();
}

TEST_F(GpioSimTest, MatrixKeyPressIsTheRightKey) {
  GpioDriver d("pi", settings(kLabel));
  std::map<ChannelId, std::string> names;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const auto n = "keys." + std::to_string(r) + "." + std::to_string(c);
      names[in(d, n)] = n;
    }
  // The key at row 1, column 2 is held: while row 1 is driven (low), column 2 reads low.
  std::atomic<bool> held{false}, quit{false};
  d.start(loop_, rec_);
  ASSERT_EQ(d.state(), DeviceState::online);
  struct Joiner {
    std::atomic<bool>& quit;
    std::thread t;
    ~Joiner() {
      quit = true;
      if (t.joinable()) t.join();
    }
  } keyboard{quit, std::thread([&] {
    int last = -1;
    while (!quit) {
      const int col = (held && sim_->value(kRow0 + 1) == 0) ? 0 : 1;
      if (col != last) sim_->pull(kCol0 + 2, col == 1);
      last = col;
      std::this_thread::sleep_for(200us);
    }
  })};
  const auto dump = [&](std::size_t from) {
    std::string out;
    for (std::size_t i = from; i < rec_.samples.size(); ++i)
      out += names[rec_.samples[i].channel] + "=" + std::to_string(rec_.samples[i].value) + " ";
    return out;
  };
  // The first full scan reports every key, all up.
  ASSERT_TRUE(run_until(loop_, [&] { return rec_.samples.size() >= 9; }));
  for (const auto& s : rec_.samples) EXPECT_EQ(s.value, 0) << names[s.channel];
  const auto before = rec_.samples.size();
  held = true;
  ASSERT_TRUE(run_until(loop_, [&] { return rec_.samples.size() > before; }));
  run_for(loop_, 500ms);  // nothing else may follow
  ASSERT_EQ(rec_.samples.size(), before + 1) << dump(before);
  EXPECT_EQ(names[rec_.samples.back().channel], "keys.1.2");
  EXPECT_EQ(rec_.samples.back().value, 1);
  held = false;
  ASSERT_TRUE(run_until(loop_, [&] { return rec_.samples.size() > before + 1; }));
  EXPECT_EQ(names[rec_.samples.back().channel], "keys.1.2");
  EXPECT_EQ(rec_.samples.back().value, 0);
  quit = true;
  keyboard.t.join();
  // Exactly one row is driven active (low) at any time.
  int low = 0;
  for (unsigned r = 0; r < 3; ++r) low += sim_->value(kRow0 + r) == 0;
  EXPECT_EQ(low, 1);
  d.stop();
}

TEST_F(GpioSimTest, ReleasedIdleRowsAreRequestedAndScanned) {
  // The default: rows open-drain (gpio-sim has no open-drain setting, so the kernel emulates
  // it). The sim cannot show a released line, so this checks the request and the scan only.
  auto s = settings(kLabel);
  s.matrices[0].idle_rows = IdleRows::released;
  GpioDriver d("pi", s);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in(d, "keys." + std::to_string(r) + "." + std::to_string(c));
  d.start(loop_, rec_);
  ASSERT_EQ(d.state(), DeviceState::online) << (rec_.states.empty() ? "" : rec_.states.back().second);
  ASSERT_TRUE(run_until(loop_, [&] { return rec_.samples.size() >= 9; }));
  for (const auto& smp : rec_.samples) EXPECT_EQ(smp.value, 0);
  d.stop();
}

TEST_F(GpioSimTest, OutputsReadBackFromTheSim) {
  GpioDriver d("pi", settings(kLabel));
  const auto lamp = out(d, "lamp"), warn = out(d, "warn");
  d.start(loop_, rec_);
  ASSERT_EQ(d.state(), DeviceState::online);
  EXPECT_EQ(sim_->value(kLamp), 0);
  EXPECT_EQ(sim_->value(kWarn), 1);  // active low, off
  d.write(lamp, 1.0);
  d.write(warn, 0.7);
  EXPECT_EQ(sim_->value(kLamp), 0);  // a change set is driven by flush(), all lines at once
  d.flush();
  EXPECT_EQ(sim_->value(kLamp), 1);
  EXPECT_EQ(sim_->value(kWarn), 0);
  d.write(lamp, 0.49);
  d.flush();
  EXPECT_EQ(sim_->value(kLamp), 0);
  d.release(lamp);  // a lamp has nothing to release: it stays as written
  EXPECT_EQ(sim_->value(kLamp), 0);
  EXPECT_EQ(d.counters().writes_out, 2u);  // one set_values per change set
  d.stop();
}

// A reload recreates the driver: the new one requests the lines with the levels the old one
// left (DriverMemory), so a lit lamp is not switched off until the new panel writes it.
TEST_F(GpioSimTest, AReloadKeepsTheOutputLevelsOfThePreviousDriver) {
  auto memory = std::make_shared<drivers::DriverMemory>();
  {
    GpioDriver d("pi", settings(kLabel), memory);
    const auto lamp = out(d, "lamp");
    d.start(loop_, rec_);
    d.write(lamp, 1.0);
    d.flush();
    ASSERT_EQ(sim_->value(kLamp), 1);
    d.stop();
  }
  GpioDriver next("pi", settings(kLabel), memory);
  out(next, "lamp");
  next.start(loop_, rec_);
  ASSERT_EQ(next.state(), DeviceState::online);
  EXPECT_EQ(sim_->value(kLamp), 1) << "requested with the level the previous panel left";
  next.stop();
}

TEST_F(GpioSimTest, BusyLineNamesTheLineTheChipAndTheHolder) {
  auto chip = GpioChip::open(kLabel);
  auto holder = OutputLines::request(chip, {{"11"}}, "someone-else");
  GpioDriver d("pi", settings(kLabel));
  d.start(loop_, rec_);
  EXPECT_EQ(d.state(), DeviceState::offline);
  ASSERT_FALSE(rec_.states.empty());
  const auto& why = rec_.states.back().second;
  EXPECT_NE(why.find("of chip " + sim_->chip() + " (" + kLabel + "): Device or resource busy"), std::string::npos) << why;
  EXPECT_NE(why.find("line 11 is used by 'someone-else'"), std::string::npos) << why;
  holder.release();
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::online; }, 3s));  // retried
  d.stop();
}

TEST_F(GpioSimTest, UnknownLineNameListsTheChipsNames) {
  auto s = settings(kLabel);
  s.inputs[2].line = LineRef{std::nullopt, "ENC_X"};
  GpioDriver d("pi", s);
  d.start(loop_, rec_);
  EXPECT_EQ(d.state(), DeviceState::offline);
  ASSERT_FALSE(rec_.states.empty());
  EXPECT_EQ(rec_.states.back().second,
            "device 'pi': input 'enc.a': no line named 'ENC_X' on chip " + sim_->chip() + " (" + kLabel + "); lines: ENC_A, ENC_B");
}

TEST_F(GpioSimTest, RemovedChipIsOfflineAndComesBack) {
  GpioDriver d("pi", settings(kLabel));
  const auto gear = in(d, "gear");
  const auto lamp = out(d, "lamp");
  d.start(loop_, rec_);
  ASSERT_EQ(d.state(), DeviceState::online);
  sim_->remove();
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::offline; }, 5s));
  for (double v : {0.0, 1.0}) {  // written while the chip is away: the latest is driven on return
    d.write(lamp, v);
    d.flush();
  }
  const auto& why = rec_.states.back().second;
  EXPECT_NE(why.find(kLabel), std::string::npos) << why;
  std::printf("offline after removal: %s\n", why.c_str());
  run_for(loop_, 500ms);  // retries against a missing chip: still offline, no crash
  EXPECT_EQ(d.state(), DeviceState::offline);
  EXPECT_NE(rec_.states.back().second.find("GPIO chip '" + std::string(kLabel) + "' not found"), std::string::npos)
      << rec_.states.back().second;
  // Plugged in again: online, and the start state delivered again.
  sim_ = std::make_unique<SimChip>(kLines, std::map<unsigned, std::string>{{kEncA, "ENC_A"}});
  const auto n = rec_.of(gear).size();
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::online; }, 5s));
  EXPECT_EQ(rec_.of(gear).size(), n + 1);  // the start state, delivered though unchanged
  EXPECT_EQ(sim_->value(kLamp), 1);
  EXPECT_GE(d.counters().reconnects, 1u);
  d.stop();
}

TEST_F(GpioSimTest, RemovedChipWithOnlyInputsIsNoticedToo) {
  // No matrix timer and no writes to fail: the event fds or the presence check must see it.
  auto s = settings(kLabel);
  s.matrices.clear();
  s.outputs.clear();
  GpioDriver d("pi", s);
  in(d, "gear");
  d.start(loop_, rec_);
  ASSERT_EQ(d.state(), DeviceState::online);
  sim_->remove();
  ASSERT_TRUE(run_until(loop_, [&] { return d.state() == DeviceState::offline; }, 5s));
  std::printf("offline after removal (inputs only): %s\n", rec_.states.back().second.c_str());
  EXPECT_NE(rec_.states.back().second.find(kLabel), std::string::npos) << rec_.states.back().second;
  d.stop();
}

}  // namespace
}  // namespace pb::gpio
