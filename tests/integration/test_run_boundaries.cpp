// `panelbridge run` at every boundary of issue 13 (start, device lost and back, peer restarted,
// reload, stop) for the families that need no kernel: sim devices, and Modbus TCP against
// libmodbus' own server on 127.0.0.1 (in this process; it keeps what it answered and received).
// Every test runs the output checker (tests/support/recording_check) on the --record file, and
// for Modbus on what the server received, with the spans the test knows (before the first read,
// while the server was down, after SIGTERM). The other families run in the kernel VM.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/child_process.hpp"
#include "support/recording_check.hpp"
#include "support/test_server.hpp"
#include "support/text_count.hpp"
#include "support/test_dir.hpp"
#include "support/wait_until.hpp"

namespace pb::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using SteadyTime = std::chrono::steady_clock::time_point;
using modbus::testing::TestServer;

struct Workdir : TestDir {
  Workdir() : TestDir("pb-bound") {}
};

// The lines of a recording, parsed.
std::vector<nlohmann::json> read_lines(const fs::path& p) {
  std::vector<nlohmann::json> out;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

// The same while the daemon still writes it: a line it is writing is not read yet.
std::vector<nlohmann::json> read_lines_so_far(const fs::path& p) {
  std::vector<nlohmann::json> out;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded()) out.push_back(std::move(j));
  }
  return out;
}

struct Rec {
  double t, value;
};
std::vector<Rec> writes_of(const std::vector<nlohmann::json>& lines, const std::string& device, const std::string& channel) {
  std::vector<Rec> out;
  for (const auto& j : lines)
    if (j.contains("device") && j["device"] == device && j["channel"] == channel && j.contains("value"))
      out.push_back({j["t"].get<double>(), j["value"].get<double>()});
  return out;
}
// Times at which `dataref` changed to `state` ("fresh", "stale", "unknown").
std::vector<double> freshness_times(const std::vector<nlohmann::json>& lines, const std::string& dataref,
                                    const std::string& state) {
  std::vector<double> out;
  for (const auto& j : lines)
    if (j.contains("freshness") && j["dataref"] == dataref && j["freshness"] == state) out.push_back(j["t"].get<double>());
  return out;
}
double first_time_of(const std::vector<nlohmann::json>& lines, const char* key) {
  for (const auto& j : lines)
    if (j.contains(key)) return j["t"].get<double>();
  return 1e9;
}
// t of every {"output":...} header (one set per runtime: start, then each reload).
std::vector<double> header_times(const std::vector<nlohmann::json>& lines) {
  std::vector<double> out;
  for (const auto& j : lines)
    if (j.contains("output") && (out.empty() || out.back() != j["t"].get<double>())) out.push_back(j["t"].get<double>());
  return out;
}

void expect_guarantee(const fs::path& p) {
  EXPECT_EQ(recording::describe(recording::check_recording_file(p.string())), "") << p;
}

// Waits (generously: a bound on a hang, not a timing check) for `text` in the daemon's log.
bool wait_for_log(const ChildProcess& p, const std::string& text, std::size_t count = 1,
                  std::chrono::seconds limit = 30s) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    const auto err = p.err();
    std::size_t n = 0;
    for (auto at = err.find(text); at != std::string::npos; at = err.find(text, at + 1)) ++n;
    if (n >= count) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

bool eventually(const std::function<bool()>& pred, std::chrono::seconds limit = 30s) {
  return wait_until(pred, limit, 10ms);
}

// ---- sim ------------------------------------------------------------------------------------

// rpm 0..3000 -> 1000..2000 us; servo.0 slews 1500 rpm/s (500 us/s) and parks at 0 rpm
// (1000 us); servo.1 has no park (it writes nothing until measured, and holds).
std::string sim_panel(const std::string& engine) {
  return "panel: bsim\n"
         "devices:\n"
         "  engine: " + engine + "\n"
         "  gauges: { driver: sim, outputs: [servo.0, servo.1] }\n"
         "inputs:\n"
         "  - { from: engine/rpm, to: sim/rpm }\n"
         "outputs:\n"
         "  - { from: sim/rpm, to: gauges/servo.0, calibrate: [[0, 1000], [3000, 2000]], slew: 1500, park: 0 }\n"
         "  - { from: sim/rpm, to: gauges/servo.1, calibrate: [[0, 1000], [3000, 2000]] }\n";
}

double us(double rpm) { return 1000.0 + rpm / 3.0; }

// Start (nothing but park before the first measurement, nothing at all without park), the
// device lost and back (park at the slew, unpark only with a value measured after the outage,
// at the slew), stop at the end of --duration (slew to park, no-park outputs hold, exit 0).
TEST(RunBoundaries, SimStartDropoutAndBackThenStop) {
  Workdir w;
  // The replay's first value comes at 0.5 s: until then rpm is unknown. The device is away
  // from 1.2 to 1.8 s; the replay reaches 600 rpm meanwhile, which the device reports on its
  // return (the value from before the outage, 2400, never counts again).
  w.write("rpm.jsonl",
          "{\"t\":0.5,\"channel\":\"rpm\",\"value\":1500}\n"
          "{\"t\":1.0,\"channel\":\"rpm\",\"value\":2400}\n"
          "{\"t\":1.5,\"channel\":\"rpm\",\"value\":600}\n"
          "{\"t\":2.6,\"channel\":\"rpm\",\"value\":1200}\n");
  auto cfg = w.write("p.yaml", sim_panel("{ driver: sim, replay: rpm.jsonl, "
                                         "faults: [{ kind: dropout, at: 1.2, duration: 0.6 }] }"));
  ChildProcess p({panelbridge_binary(), "run", "--config", cfg.string(), "--duration", "3.6", "--record",
                  (w.dir / "out.jsonl").string()});
  ASSERT_EQ(p.wait(), 0) << p.err();
  expect_guarantee(w.dir / "out.jsonl");
  const auto lines = read_lines(w.dir / "out.jsonl");
  const auto fresh = freshness_times(lines, "sim/rpm", "fresh");
  const auto stale = freshness_times(lines, "sim/rpm", "stale");
  ASSERT_EQ(fresh.size(), 2u) << p.err();  // first measured, and again after the dropout
  ASSERT_EQ(stale.size(), 1u);
  const double stop = first_time_of(lines, "stop");
  const auto s0 = writes_of(lines, "gauges", "servo.0"), s1 = writes_of(lines, "gauges", "servo.1");
  ASSERT_FALSE(s0.empty());
  ASSERT_FALSE(s1.empty());
  // Start: park only before the first measurement; the no-park output wrote nothing.
  for (const auto& r : s0)
    if (r.t < fresh[0]) {
      EXPECT_DOUBLE_EQ(r.value, 1000.0) << "t=" << r.t;
    }
  EXPECT_GE(s1.front().t, fresh[0]);
  EXPECT_NEAR(s1.front().value, us(1500), 1e-6);
  // Away: the no-park output holds (writes nothing); back, it goes to the value measured
  // after the outage (600 rpm), never to the one from before it (2400).
  for (const auto& r : s1) EXPECT_FALSE(r.t > stale[0] && r.t < fresh[1]) << "servo.1 wrote while away, t=" << r.t;
  // servo.0 left for park while away; back, it heads from there to 600 rpm's 1200 us, never
  // toward 2400's 1800 us (at most it finishes the park step it was on).
  double at_return = 1000.0;
  for (const auto& r : s0)
    if (r.t < fresh[1]) at_return = r.value;
  double before_2_6 = at_return;
  for (const auto& r : s0)
    if (r.t >= fresh[1] && r.t < 2.6) {
      EXPECT_LE(r.value, std::max(at_return, us(600)) + 1e-6) << "t=" << r.t;
      before_2_6 = r.value;
    }
  EXPECT_NEAR(before_2_6, us(600), 1e-6);
  bool saw_600 = false;
  for (const auto& r : s1) saw_600 = saw_600 || (r.t >= fresh[1] && std::abs(r.value - us(600)) < 1e-6);
  EXPECT_TRUE(saw_600);
  // Stop: servo.0 ends at park; servo.1 (no park) holds: nothing after the stop began.
  EXPECT_NEAR(s0.back().value, 1000.0, 1e-6);
  EXPECT_GE(s0.back().t, stop);
  EXPECT_LT(s1.back().t, stop);
}

// Reload (SIGHUP): the outputs hold where they are, no jump, no flicker to park; the new panel
// carries on from there. Then SIGTERM slews to park and exits 0.
TEST(RunBoundaries, SimReloadHoldsWithoutParkFlickerThenSigtermSlewsToPark) {
  Workdir w;
  const std::string engine = "{ driver: sim, channels: { rpm: { generate: constant, value: 2100 } } }";
  auto cfg = w.write("p.yaml", sim_panel(engine));
  ChildProcess p(run_recording(cfg.string(), (w.dir / "out.jsonl").string()));
  ASSERT_TRUE(wait_for_log(p, "device gauges online"));
  // 2100 rpm at 1500 rpm/s: settled at 1700 us (both outputs).
  ASSERT_TRUE(eventually([&] {
    const auto lines = read_lines_so_far(w.dir / "out.jsonl");
    const auto s0 = writes_of(lines, "gauges", "servo.0"), s1 = writes_of(lines, "gauges", "servo.1");
    return !s0.empty() && !s1.empty() && std::abs(s0.back().value - us(2100)) < 1e-6 &&
           std::abs(s1.back().value - us(2100)) < 1e-6;
  })) << p.err();
  w.write("p.yaml", sim_panel(engine));  // the same panel, read again
  p.signal(SIGHUP);
  ASSERT_TRUE(wait_for_log(p, "reloaded")) << p.err();
  // The test's subject: for half a second after the reload nothing moves (no park flicker).
  std::this_thread::sleep_for(500ms);
  p.signal(SIGTERM);
  ASSERT_EQ(p.wait(), 0) << p.err();
  expect_guarantee(w.dir / "out.jsonl");
  const auto lines = read_lines(w.dir / "out.jsonl");
  const auto headers = header_times(lines);
  ASSERT_EQ(headers.size(), 2u);  // the start and the reload
  const double stop = first_time_of(lines, "stop");
  const auto s0 = writes_of(lines, "gauges", "servo.0"), s1 = writes_of(lines, "gauges", "servo.1");
  ASSERT_FALSE(s0.empty());
  for (const auto& r : s0)
    if (r.t >= headers[1] && r.t < stop) {
      EXPECT_NEAR(r.value, us(2100), 1e-6) << "moved during the reload, t=" << r.t;
    }
  for (const auto& r : s1)
    if (r.t >= headers[1]) {
      EXPECT_NEAR(r.value, us(2100), 1e-6) << "t=" << r.t;
    }
  EXPECT_NEAR(s0.back().value, 1000.0, 1e-6);
  EXPECT_GE(s0.back().t, stop);
}

// ---- Modbus ---------------------------------------------------------------------------------

// holding 0 rpm, 3 missing (the unit refuses it), 5 oil; outputs at 20..23:
//   needle   rpm, slew 500 per s, park 0
//   gauge2   rpm / 10 + 100, no slew, park 0 (written 100)
//   oilgauge oil, no park
//   lamp     `missing` (never read), park 0
// A sim output follows oil too, so the --record file has writes for the checker.
std::string modbus_panel(int port) {
  return "panel: bmb\n"
         "devices:\n"
         "  plc:\n"
         "    driver: modbus\n"
         "    tcp: { host: 127.0.0.1, port: " + std::to_string(port) + " }\n"
         "    response_timeout_ms: 200\n"
         "    reconnect: { first_ms: 20, max_ms: 200 }\n"
         "    channels:\n"
         "      - { name: rpm, table: holding, address: 0, poll_hz: 50 }\n"
         "      - { name: missing, table: holding, address: 3, poll_hz: 50 }\n"
         "      - { name: oil, table: holding, address: 5, poll_hz: 50 }\n"
         "      - { name: needle, table: holding, address: 20, direction: output }\n"
         "      - { name: gauge2, table: holding, address: 21, direction: output }\n"
         "      - { name: oilgauge, table: holding, address: 22, direction: output }\n"
         "      - { name: lamp, table: holding, address: 23, direction: output }\n"
         "  gauges: { driver: sim, outputs: [servo.0] }\n"
         "inputs:\n"
         "  - { from: plc/rpm, to: sim/rpm }\n"
         "  - { from: plc/missing, to: sim/missing }\n"
         "  - { from: plc/oil, to: sim/oil }\n"
         "outputs:\n"
         "  - { from: sim/rpm, to: plc/needle, slew: 500, park: 0 }\n"
         "  - { from: sim/rpm, to: plc/gauge2, calibrate: [[0, 100], [1000, 200]], park: 0 }\n"
         "  - { from: sim/oil, to: plc/oilgauge }\n"
         "  - { from: sim/missing, to: plc/lamp, park: 0 }\n"
         "  - { from: sim/oil, to: gauges/servo.0, calibrate: [[0, 1000], [100, 2000]], slew: 100, park: 0 }\n";
}

// The unit modbus_panel reads: rpm 600, oil 40, and address 3 refused (exception 02).
// Where the modbus panel drives its outputs from the server's inputs: the needle at 600, oil at 40.
bool outputs_settled(TestServer& server) { return server.holding(20) == 600 && server.holding(22) == 40; }

std::unique_ptr<TestServer> modbus_server() {
  auto server = TestServer::tcp();
  server->set_holding(0, {600});
  server->set_holding(5, {40});
  server->refuse(modbus::Table::holding, 3, 3);
  return server;
}

struct ServerWrites {
  // Per register: what the server received, as seconds since `t0`. `changes`: only the writes
  // that changed the register (a rewrite of the same value changes nothing on the device).
  static std::vector<recording::Write> of(const TestServer& s, int address, SteadyTime t0, bool changes) {
    std::vector<recording::Write> out;
    for (const auto& [t, v] : s.holding_writes(address)) {
      if (changes && !out.empty() && out.back().value == v) continue;
      out.push_back({std::chrono::duration<double>(t - t0).count(), double(v)});
    }
    return out;
  }
};

double since(SteadyTime t0, SteadyTime t) { return std::chrono::duration<double>(t - t0).count(); }

// Start (park, or nothing, until each value is read), a merged read the unit refuses (split
// until the refused address is found; the rest read at its rate), the server killed and
// restarted (it receives only the latest values; unpark with values read after the restart, at
// the slew), then SIGTERM (slew to park, no-park outputs hold, exit 0).
TEST(RunBoundaries, ModbusStartRefusedAddressServerRestartAndStop) {
  Workdir w;
  auto server = modbus_server();
  ASSERT_TRUE(server->start());
  auto cfg = w.write("p.yaml", modbus_panel(server->port()));
  const SteadyTime t0 = std::chrono::steady_clock::now();
  ChildProcess p(run_recording(cfg.string(), (w.dir / "out.jsonl").string()));
  // The needle reaches 600 at its slew; oil and rpm are read although the read they were
  // merged into is refused.
  ASSERT_TRUE(eventually([&] { return outputs_settled(*server); })) << p.err();
  ASSERT_TRUE(wait_for_log(p, "refuses to read holding 3 (channel 'missing')")) << p.err();
  const auto first_rpm = server->first_read_of(3, 0), first_oil = server->first_read_of(3, 5);
  ASSERT_TRUE(first_rpm && first_oil);

  // The server dies; the daemon parks; meanwhile the registers change. Then it restarts,
  // having lost its registers.
  const SteadyTime killed = std::chrono::steady_clock::now();
  server->stop();
  ASSERT_TRUE(wait_for_log(p, "device plc offline", 2)) << p.err();  // the first: while connecting at start
  // The park values are written to the (absent) device: wait until the park slew has stepped
  // (the sim servo, fed by the same unit and stepped by the same timer as the needle, has
  // written since the unit's values went stale).
  ASSERT_TRUE(eventually([&] {
    const auto lines = read_lines_so_far(w.dir / "out.jsonl");
    const auto stale = freshness_times(lines, "sim/oil", "stale");
    if (stale.empty()) return false;
    for (const auto& r : writes_of(lines, "gauges", "servo.0"))
      if (r.t > stale.back()) return true;
    return false;
  })) << p.err();
  server->clear();
  server->set_holding(0, {300});
  server->set_holding(5, {70});
  const SteadyTime restarted = std::chrono::steady_clock::now();
  ASSERT_TRUE(server->start());
  ASSERT_TRUE(eventually([&] { return server->holding(20) == 300 && server->holding(22) == 70; })) << p.err();
  const auto rpm_again = server->first_read_of(3, 0, restarted), oil_again = server->first_read_of(3, 5, restarted);
  ASSERT_TRUE(rpm_again && oil_again);

  const SteadyTime term = std::chrono::steady_clock::now();
  p.signal(SIGTERM);
  ASSERT_EQ(p.wait(), 0) << p.err();
  expect_guarantee(w.dir / "out.jsonl");

  // The refused channel: reported once, by unit, table, address and name; never read.
  EXPECT_EQ(count_of(p.err(), "refuses to read holding 3 (channel 'missing')"), 1u) << p.err();
  EXPECT_FALSE(server->first_read_of(3, 3).has_value());

  const double k = since(t0, killed), s = since(t0, term);
  const double inf = 1e9;
  // The server's receive times bunch writes the daemon made a tick apart (a write waits for the
  // read in progress, more so on a busy machine): on them the needle is judged by the park
  // windows only (toward park, never away); its slew is judged on the recording
  // (expect_guarantee above), in the daemon's own time.
  recording::OutputRule needle{0.0, 500.0, false, 25.0, 0.1, /*times_from_outside=*/true};
  EXPECT_EQ(recording::describe(recording::check_writes(
                "plc/needle", ServerWrites::of(*server, 20, t0, true),
                {{0, since(t0, *first_rpm)}, {k, since(t0, *rpm_again)}, {s, inf}}, needle)),
            "");
  recording::OutputRule gauge2{100.0, std::nullopt, false, 1e-6, 0.1};
  EXPECT_EQ(recording::describe(recording::check_writes(
                "plc/gauge2", ServerWrites::of(*server, 21, t0, true),
                {{0, since(t0, *first_rpm)}, {k, since(t0, *rpm_again)}, {s, inf}}, gauge2)),
            "");
  recording::OutputRule oilgauge{std::nullopt, std::nullopt, false, 1e-6, 0.1};
  EXPECT_EQ(recording::describe(recording::check_writes(
                "plc/oilgauge", ServerWrites::of(*server, 22, t0, true),
                {{0, since(t0, *first_oil)}, {k, since(t0, *oil_again)}, {s, inf}}, oilgauge)),
            "");
  recording::OutputRule lamp{0.0, std::nullopt, false, 1e-6, 0};
  EXPECT_EQ(recording::describe(recording::check_writes("plc/lamp", ServerWrites::of(*server, 23, t0, true),
                                                        {{0, inf}}, lamp)),
            "");

  // The restarted server received the latest values only: gauge2 (no slew) its park value
  // first, the needle a value nearer park than the last it had (never the old 600 again), and
  // the no-park oil gauge its last value (40) once, before the new one.
  auto after = [&](int address) {
    std::vector<std::uint16_t> v;
    for (const auto& [t, value] : server->holding_writes(address))
      if (t >= restarted) v.push_back(value);
    return v;
  };
  const auto g2 = after(21), nd = after(20), og = after(22);
  ASSERT_FALSE(g2.empty());
  EXPECT_EQ(g2.front(), 100) << "gauge2's first value after the restart";
  ASSERT_FALSE(nd.empty());
  EXPECT_LT(nd.front(), 600) << "the needle's first value after the restart";
  for (auto v : nd) EXPECT_LE(v, 600);
  ASSERT_FALSE(og.empty());
  EXPECT_EQ(og.front(), 40);
  EXPECT_EQ(og.back(), 70);
  // Stop: the needle at park; the no-park oil gauge held its value.
  EXPECT_EQ(server->holding(20), 0);
  EXPECT_EQ(server->holding(21), 100);
  EXPECT_EQ(server->holding(22), 70);
  EXPECT_EQ(server->holding(23), 0);  // the never-read lamp: its park value, all along
}

// SIGKILL, then the daemon started again (as systemd's Restart= does): the registers keep the
// killed run's last values until the new run writes (nothing parks on a kill); the new run is a
// cold start of its own: park (or nothing) until each value is read, then the values read now,
// the needle at its slew from park; nothing of the killed run's values comes back.
TEST(RunBoundaries, ModbusSigkillThenRestartIsAColdStartFromWhatTheUnitHoldsNow) {
  Workdir w;
  auto server = modbus_server();
  ASSERT_TRUE(server->start());
  auto cfg = w.write("p.yaml", modbus_panel(server->port()));
  {
    ChildProcess killed({panelbridge_binary(), "run", "--config", cfg.string()});
    ASSERT_TRUE(eventually([&] { return outputs_settled(*server); })) << killed.err();
    killed.signal(SIGKILL);
    ASSERT_EQ(killed.wait(), 128 + SIGKILL);
  }
  const SteadyTime t0 = std::chrono::steady_clock::now();
  // The test's subject: nothing happens after a kill (no park arrives later), so a while passes.
  std::this_thread::sleep_for(300ms);
  // Nothing parked: the unit holds the killed run's values.
  EXPECT_EQ(server->holding(20), 600);
  EXPECT_EQ(server->holding(21), 160);
  EXPECT_EQ(server->holding(22), 40);
  server->set_holding(0, {300});
  server->set_holding(5, {70});

  ChildProcess p(run_recording(cfg.string(), (w.dir / "out.jsonl").string()));
  ASSERT_TRUE(eventually([&] { return server->holding(20) == 300 && server->holding(22) == 70; })) << p.err();
  const auto first_rpm = server->first_read_of(3, 0, t0), first_oil = server->first_read_of(3, 5, t0);
  ASSERT_TRUE(first_rpm && first_oil);
  const SteadyTime term = std::chrono::steady_clock::now();
  p.signal(SIGTERM);
  ASSERT_EQ(p.wait(), 0) << p.err();
  expect_guarantee(w.dir / "out.jsonl");

  const double s = since(t0, term), inf = 1e9;
  auto writes = [&](int address) {
    std::vector<recording::Write> out;
    for (const auto& w : ServerWrites::of(*server, address, t0, false))
      if (w.t >= 0) out.push_back(w);
    return out;
  };
  recording::OutputRule needle{0.0, 500.0, false, 25.0, 0.1, /*times_from_outside=*/true};
  EXPECT_EQ(recording::describe(recording::check_writes("plc/needle", writes(20),
                                                        {{0, since(t0, *first_rpm)}, {s, inf}}, needle)),
            "");
  recording::OutputRule gauge2{100.0, std::nullopt, false, 1e-6, 0.1};
  EXPECT_EQ(recording::describe(recording::check_writes("plc/gauge2", writes(21),
                                                        {{0, since(t0, *first_rpm)}, {s, inf}}, gauge2)),
            "");
  recording::OutputRule oilgauge{std::nullopt, std::nullopt, false, 1e-6, 0.1};
  EXPECT_EQ(recording::describe(recording::check_writes("plc/oilgauge", writes(22),
                                                        {{0, since(t0, *first_oil)}, {s, inf}}, oilgauge)),
            "");
  // The new run's first writes: park for the needle and gauge2 (a cold start does not know
  // where the killed run left them), nothing for the no-park oil gauge until oil is read, and
  // never the killed run's 600, 160 or 40.
  const auto nd = writes(20), g2 = writes(21), og = writes(22);
  ASSERT_FALSE(nd.empty());
  EXPECT_EQ(nd.front().value, 0.0);
  for (const auto& x : nd) EXPECT_LE(x.value, 300.0);
  ASSERT_FALSE(g2.empty());
  EXPECT_EQ(g2.front().value, 100.0);
  for (const auto& x : g2) EXPECT_NE(x.value, 160.0);
  ASSERT_FALSE(og.empty());
  EXPECT_GE(og.front().t, since(t0, *first_oil));
  for (const auto& x : og) EXPECT_EQ(x.value, 70.0);
  EXPECT_EQ(server->holding(20), 0);    // SIGTERM: the needle at park
  EXPECT_EQ(server->holding(22), 70);   // the no-park gauge held
}

// Reload (SIGHUP) of a Modbus panel: the new driver connects afresh and writes where the
// outputs are (no jump, no park in between); then SIGTERM slews to park.
TEST(RunBoundaries, ModbusReloadHoldsTheOutputsThenSigtermSlewsToPark) {
  Workdir w;
  auto server = modbus_server();
  ASSERT_TRUE(server->start());
  auto cfg = w.write("p.yaml", modbus_panel(server->port()));
  const SteadyTime t0 = std::chrono::steady_clock::now();
  ChildProcess p(run_recording(cfg.string(), (w.dir / "out.jsonl").string()));
  ASSERT_TRUE(eventually([&] { return outputs_settled(*server); })) << p.err();
  const auto first_rpm = server->first_read_of(3, 0);
  ASSERT_TRUE(first_rpm);
  w.write("p.yaml", modbus_panel(server->port()));
  const SteadyTime hup = std::chrono::steady_clock::now();
  p.signal(SIGHUP);
  ASSERT_TRUE(wait_for_log(p, "reloaded")) << p.err();
  ASSERT_TRUE(eventually([&] { return server->first_read_of(3, 0, hup).has_value(); }));
  // The test's subject: the new driver reads and writes for a while and nothing moves.
  std::this_thread::sleep_for(300ms);
  const SteadyTime term = std::chrono::steady_clock::now();
  p.signal(SIGTERM);
  ASSERT_EQ(p.wait(), 0) << p.err();
  expect_guarantee(w.dir / "out.jsonl");
  for (const auto& [t, v] : server->holding_writes(20))
    if (t >= hup && t < term) {
      EXPECT_EQ(v, 600) << "the needle moved during the reload";
    }
  for (const auto& [t, v] : server->holding_writes(21))
    if (t >= hup && t < term) {
      EXPECT_EQ(v, 160) << "gauge2 moved during the reload";
    }
  recording::OutputRule needle{0.0, 500.0, false, 25.0, 0.1, /*times_from_outside=*/true};  // see the test above
  EXPECT_EQ(recording::describe(recording::check_writes("plc/needle", ServerWrites::of(*server, 20, t0, true),
                                                        {{0, since(t0, *first_rpm)}, {since(t0, term), 1e9}}, needle)),
            "");
  EXPECT_EQ(server->holding(20), 0);
}

}  // namespace
}  // namespace pb::test
