// The sim driver behind the driver contract, on a real Asio loop.
#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <span>
#include <vector>

#include "drivers/sim/sim_driver.hpp"

namespace pb::sim {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;

struct Events : drivers::DriverEvents {
  std::vector<std::pair<ChannelId, double>> samples;
  std::vector<drivers::Clock::time_point> times;
  std::vector<DeviceState> states;
  int stale = 0;
  void on_sample(ChannelId c, double v, drivers::Clock::time_point t) override {
    samples.emplace_back(c, v);
    times.push_back(t);
  }
  void on_stale(ChannelId) override { ++stale; }
  void on_state(DeviceState s, std::string_view) override { states.push_back(s); }
};

struct SimFixture : ::testing::Test {
  boost::asio::io_context loop;
  Events events;
  SimContext ctx{drivers::Clock::now(), std::make_shared<OutputRecorder>()};
  void spin(std::chrono::milliseconds d) {
    loop.restart();
    loop.run_for(d);
  }
  // Runs the loop until `done` (a generous bound on a hang, not a timing check: a busy
  // machine delays the timers, never fails the test).
  bool spin_until(const std::function<bool()>& done, std::chrono::seconds limit = 10s) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (!done() && std::chrono::steady_clock::now() < end) spin(10ms);
    return done();
  }
  static SimSettings with_input(const std::string& name, GeneratorKind k = GeneratorKind::none) {
    SimSettings s;
    s.inputs[name].kind = k;
    return s;
  }
  // The input `name` under one fault.
  static SimSettings with_fault(const std::string& name, FaultSpec fault) {
    auto s = with_input(name);
    s.faults.push_back(std::move(fault));
    return s;
  }
};

TEST_F(SimFixture, UnknownChannelsAreErrorsThatListTheDeclaredOnes) {
  auto s = with_input("axis.Z");
  s.outputs = {"servo.0"};
  SimDriver d("quadrant", s, ctx);
  auto in = d.bind_input("axis.Q");
  ASSERT_TRUE(std::holds_alternative<std::string>(in));
  EXPECT_EQ(std::get<std::string>(in),
            "device quadrant (sim) has no input channel 'axis.Q'; declare it under channels: (declared: axis.Z)");
  auto out = d.bind_output("servo.9");
  ASSERT_TRUE(std::holds_alternative<std::string>(out));
  EXPECT_EQ(std::get<std::string>(out), "device quadrant (sim) has no output channel 'servo.9'; its outputs: servo.0");
  EXPECT_TRUE(std::holds_alternative<ChannelId>(d.bind_output("servo.0")));
}

TEST_F(SimFixture, StartReportsOnlineAndTheStateOfEveryInput) {
  auto s = with_input("button.1", GeneratorKind::constant);
  s.inputs["button.1"].value = 1;
  SimDriver d("panel", s, ctx);
  ASSERT_EQ(std::get<ChannelId>(d.bind_input("button.1")), 0u);
  d.start(loop, events);
  ASSERT_EQ(events.states.size(), 1u);
  EXPECT_EQ(events.states[0], DeviceState::online);
  ASSERT_EQ(events.samples.size(), 1u);  // switches report their state at start
  EXPECT_EQ(events.samples[0].second, 1.0);
  spin(50ms);
  EXPECT_EQ(events.samples.size(), 1u);  // a constant never fires again
}

TEST_F(SimFixture, InjectDeliversOnlyChanges) {
  SimDriver d("panel", with_input("x"), ctx);
  d.bind_input("x");
  d.start(loop, events);
  events.samples.clear();
  d.inject("x", 5);
  d.inject("x", 5);
  d.inject("x", 6);
  ASSERT_EQ(events.samples.size(), 2u);
  EXPECT_EQ(events.samples[1].second, 6.0);
}

// A quiet channel (a square wave between its edges) is not generated again at every report,
// but a value injected meanwhile is still replaced at the next report by what the generator
// gives, as before the skip (issue 28): the skip holds only while its report is the generator's.
TEST_F(SimFixture, AnInjectedValueOnAQuietChannelGivesWayToItsGeneratorAtTheNextReport) {
  SimSettings s;
  s.rate_hz = 100;
  s.inputs["sw"].kind = GeneratorKind::square;  // 0 for the first 50 s
  s.inputs["sw"].period = 100;
  s.inputs["sw"].max = 1;
  s.inputs["lever"].kind = GeneratorKind::ramp;  // changes at every report: the device reports at 100 Hz
  s.inputs["lever"].period = 1000;
  s.inputs["lever"].max = 1000;
  SimDriver d("panel", s, ctx);
  const auto sw = std::get<ChannelId>(d.bind_input("sw"));
  d.bind_input("lever");
  d.start(loop, events);
  auto reports_of_sw = [&] {
    std::vector<double> v;
    for (const auto& [c, value] : events.samples)
      if (c == sw) v.push_back(value);
    return v;
  };
  ASSERT_TRUE(spin_until([&] { return events.samples.size() > 5; }));
  ASSERT_EQ(reports_of_sw(), std::vector<double>{0}) << "reported once, at start";
  d.inject("sw", 5);
  ASSERT_TRUE(spin_until([&] { return reports_of_sw().size() >= 3; }));
  EXPECT_EQ(reports_of_sw(), (std::vector<double>{0, 5, 0})) << "the next report is the generator's again";
  const auto before = events.samples.size();
  ASSERT_TRUE(spin_until([&] { return events.samples.size() > before + 5; }));
  EXPECT_EQ(reports_of_sw().size(), 3u) << "and quiet after it";
}

TEST_F(SimFixture, ReplayLinesArriveInOrderAtTheirTimes) {
  const auto path = std::filesystem::temp_directory_path() / ("pb-replay-" + std::to_string(getpid()) + ".jsonl");
  std::ofstream(path) << "{\"t\":0.10,\"channel\":\"x\",\"value\":2}\n\n{\"t\":0.05,\"channel\":\"x\",\"value\":1}\n";
  auto s = with_input("x");
  s.replay = path.string();
  SimDriver d("panel", s, ctx);
  d.bind_input("x");
  d.start(loop, events);
  ASSERT_TRUE(spin_until([&] { return events.samples.size() >= 3; }));
  spin(50ms);  // nothing else follows
  std::filesystem::remove(path);
  ASSERT_EQ(events.samples.size(), 3u);  // 0 at start (generate: none), then the two lines
  EXPECT_EQ(events.samples[1].second, 1.0);
  EXPECT_EQ(events.samples[2].second, 2.0);
  // Delivered (and stamped) no earlier than its line says: t = 0.10 s after the epoch.
  EXPECT_GE(events.times[2] - ctx.epoch, 100ms);
}

TEST_F(SimFixture, BadReplayLineNamesTheFileAndLine) {
  const auto path = std::filesystem::temp_directory_path() / ("pb-replay-bad-" + std::to_string(getpid()) + ".jsonl");
  std::ofstream(path) << "{\"t\":0.1,\"channel\":\"x\",\"value\":2}\n{\"t\":\"soon\"}\n";
  std::string why;
  EXPECT_FALSE(read_replay(path.string(), &why).has_value());
  EXPECT_EQ(why, path.string() + ":2: expected {\"t\":SECONDS,\"channel\":\"NAME\",\"value\":NUMBER}");
  std::filesystem::remove(path);
}

TEST_F(SimFixture, StuckFaultHoldsTheValueThenReleasesIt) {
  SimDriver d("panel", with_fault("x", {FaultKind::stuck, 0.0, 0.2, "x", 0}), ctx);
  d.bind_input("x");
  d.start(loop, events);
  d.inject("x", 7);  // held at the value before the fault: 0
  EXPECT_EQ(events.samples.back().second, 0.0);
  spin(300ms);
  d.inject("x", 7);
  EXPECT_EQ(events.samples.back().second, 7.0);
}

TEST_F(SimFixture, NoiseFaultAddsAtMostItsAmount) {
  SimDriver d("panel", with_fault("x", {FaultKind::noise, 0.0, 10.0, "x", 0.5}), ctx);
  d.bind_input("x");
  d.start(loop, events);
  for (int i = 0; i < 20; ++i) {
    d.inject("x", 100.0 + i);
    EXPECT_LE(std::abs(events.samples.back().second - (100.0 + i)), 0.5);
  }
}

TEST_F(SimFixture, LatencyFaultDelaysDelivery) {
  SimDriver d("panel", with_fault("x", {FaultKind::latency, 0.0, 10.0, "", 0.1}), ctx);
  d.bind_input("x");
  d.start(loop, events);
  spin(150ms);
  events.samples.clear();
  events.times.clear();
  const auto sent = drivers::Clock::now();
  d.inject("x", 3);
  EXPECT_TRUE(events.samples.empty());
  ASSERT_TRUE(spin_until([&] { return !events.samples.empty(); }));
  ASSERT_EQ(events.samples.size(), 1u);
  EXPECT_GE(events.times[0] - sent, 100ms);
}

TEST_F(SimFixture, DropoutKeepsOnlyTheLatestWriteAndRecordsItOnReturn) {
  SimDriver d("panel", with_fault("x", {FaultKind::dropout, 0.05, 0.1, "", 0}), ctx);
  d.bind_input("x");
  auto out = std::get<ChannelId>(d.bind_output("servo.0"));
  d.start(loop, events);
  spin(80ms);
  ASSERT_EQ(d.state(), DeviceState::offline);
  EXPECT_EQ(events.stale, 1);  // its inputs went stale
  d.write(out, 1400);          // while away: kept, not recorded
  d.write(out, 1500);
  EXPECT_TRUE(ctx.recorder->records().empty());
  spin(150ms);
  ASSERT_EQ(d.state(), DeviceState::online);
  ASSERT_EQ(ctx.recorder->records().size(), 1u);  // the latest only, once back
  EXPECT_EQ(ctx.recorder->records()[0].channel, "servo.0");
  EXPECT_EQ(ctx.recorder->records()[0].value, 1500);
  EXPECT_GE(ctx.recorder->records()[0].t, 0.15);
  EXPECT_EQ(events.states, (std::vector<DeviceState>{DeviceState::online, DeviceState::offline, DeviceState::online}));
}

// What the runtime writes when the device comes back (from inside on_state) is what lands; the
// value kept from the outage is not recorded after it.
TEST_F(SimFixture, ARewriteOnReturnSupersedesTheKeptValue) {
  struct Rewriter : Events {
    SimDriver* d = nullptr;
    ChannelId out = 0;
    void on_state(DeviceState s, std::string_view why) override {
      Events::on_state(s, why);
      if (s == DeviceState::online && states.size() > 1) d->write(out, 1600);
    }
  } rewriter;
  SimDriver d("panel", with_fault("x", {FaultKind::dropout, 0.05, 0.1, "", 0}), ctx);
  d.bind_input("x");
  rewriter.d = &d;
  rewriter.out = std::get<ChannelId>(d.bind_output("servo.0"));
  d.start(loop, rewriter);
  spin(80ms);
  d.write(rewriter.out, 1500);
  spin(150ms);
  ASSERT_EQ(ctx.recorder->records().size(), 1u);
  EXPECT_EQ(ctx.recorder->records()[0].value, 1600);
}

// After a dropout every input reports once, changed or not (the runtime marks it fresh by that
// sample), and a replayed channel reports what the replay reached while the device was away.
TEST_F(SimFixture, EveryInputReportsItsStateAgainAfterADropout) {
  const auto dir = std::filesystem::temp_directory_path() / ("pb-sim-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "r.jsonl") << "{\"t\":0.0,\"channel\":\"r\",\"value\":1}\n"
                                 << "{\"t\":0.1,\"channel\":\"r\",\"value\":2}\n";
  auto s = with_input("x");
  s.inputs["x"].kind = GeneratorKind::constant;
  s.inputs["x"].value = 7;
  s.replay = (dir / "r.jsonl").string();
  s.faults.push_back({FaultKind::dropout, 0.05, 0.1, "", 0});
  SimDriver d("panel", s, ctx);
  const auto x = std::get<ChannelId>(d.bind_input("x"));
  const auto r = std::get<ChannelId>(d.bind_input("r"));
  d.start(loop, events);
  spin(300ms);
  std::filesystem::remove_all(dir);
  const auto got = events.samples;
  // x and r report in either order at start and on return; compare per channel.
  auto of = [](const std::vector<std::pair<ChannelId, double>>& v, ChannelId c) {
    std::vector<double> out;
    for (const auto& [ch, value] : v)
      if (ch == c) out.push_back(value);
    return out;
  };
  EXPECT_EQ(of(got, x), (std::vector<double>{7, 7}));
  EXPECT_EQ(of(got, r), (std::vector<double>{1, 2}));  // 2 was replayed while away: reported on return
  EXPECT_EQ(events.stale, 2);
}

// read_every_ms (the HID key's twin): what each batch held, when it arrived, and how many
// reads the driver had made by then.
struct PacedEvents : drivers::DriverEvents {
  struct Batch {
    std::vector<drivers::Sample> samples;
    drivers::Clock::time_point stamp, arrived;
    std::uint64_t reads = 0;
  };
  const SimDriver* driver = nullptr;
  std::vector<Batch> batches;
  void on_sample(ChannelId c, double v, drivers::Clock::time_point t) override {
    on_samples(std::vector<drivers::Sample>{{c, v}}, t);
  }
  void on_samples(std::span<const drivers::Sample> s, drivers::Clock::time_point t) override {
    batches.push_back({{s.begin(), s.end()}, t, drivers::Clock::now(), driver->counters().reads});
  }
  void on_stale(ChannelId) override {}
  void on_state(DeviceState, std::string_view) override {}
};

// A ramp sampled at 200 Hz, read every 50 ms: about ten samples a read, each still its own
// batch, stamped with its own time and holding the ramp's value at that time.
TEST_F(SimFixture, ReadEveryDrainsAStreamOncePerIntervalEachSampleItsOwnBatchAtItsOwnTime) {
  for (const auto every : {50ms, 0ms}) {
    SCOPED_TRACE("read_every_ms " + std::to_string(every.count()));
    auto s = with_input("axis.X", GeneratorKind::ramp);
    s.inputs["axis.X"].period = 100;  // value = t / 100: every sample differs
    s.rate_hz = 200;
    s.read_every = every;
    SimContext c{drivers::Clock::now(), nullptr};
    SimDriver d("quadrant", s, c);
    d.bind_input("axis.X");
    PacedEvents ev;
    ev.driver = &d;
    boost::asio::io_context l;
    d.start(l, ev);
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (ev.batches.size() < 60 && std::chrono::steady_clock::now() < end) l.run_for(10ms);
    d.stop();
    ASSERT_GE(ev.batches.size(), 60u);
    for (std::size_t i = 0; i < ev.batches.size(); ++i) {
      const auto& b = ev.batches[i];
      ASSERT_EQ(b.samples.size(), 1u);
      const double t = std::chrono::duration<double>(b.stamp - c.epoch).count();
      EXPECT_NEAR(b.samples[0].value, t / 100, 1e-9) << "batch " << i;  // the ramp at its stamp
      if (i > 0) {
        EXPECT_GT(b.stamp, ev.batches[i - 1].stamp);
      }
      EXPECT_GE(b.arrived, b.stamp);
    }
    const auto reads = ev.batches.back().reads;
    if (every > 0ms) {  // a loaded machine only makes the reads fewer
      EXPECT_LE(reads * 3, ev.batches.size()) << reads << " reads for " << ev.batches.size() << " samples";
    } else {
      EXPECT_EQ(reads, ev.batches.size());  // each sample read as it comes
    }
  }
}

// Two changes 10 ms apart, read every 50 ms: the first after a quiet spell is read at once
// (a read of its own); the second, inside the interval, waits for its end and keeps its time.
TEST_F(SimFixture, ReadEveryReadsAChangeAfterAQuietSpellAtOnceAndHoldsOneInsideTheInterval) {
  auto s = with_input("button.1", GeneratorKind::steps);
  s.inputs["button.1"].steps = {{0.0, 0}, {0.30, 1}, {0.31, 2}};
  s.read_every = 50ms;
  SimDriver d("switches", s, ctx);
  d.bind_input("button.1");
  PacedEvents ev;
  ev.driver = &d;
  d.start(loop, ev);
  ASSERT_TRUE(spin_until([&] { return !ev.batches.empty() && ev.batches.back().samples[0].value == 2; }));
  d.stop();
  ASSERT_EQ(ev.batches.size(), 3u);  // 0 at start, then 1, then 2
  const auto& one = ev.batches[1];
  const auto& two = ev.batches[2];
  EXPECT_LT(one.reads, two.reads);  // not held back to be read with the second
  EXPECT_GE(one.stamp - ctx.epoch, 300ms);
  EXPECT_NEAR(std::chrono::duration<double>(two.stamp - ctx.epoch).count(), 0.31, 1e-6);  // its own time
  EXPECT_GE(two.arrived - one.stamp, 50ms - 1us);  // read an interval after the first read
}

}  // namespace
}  // namespace pb::sim
