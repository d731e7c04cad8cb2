// The driver against a real libmodbus server on 127.0.0.1: both directions, every type and
// word order, merged reads, write on change, reconnects, exceptions, silent and slow units.
#include <gtest/gtest.h>

#include "support/driver_rig.hpp"
#include "support/event_recorder.hpp"
#include "support/test_server.hpp"

namespace pb::modbus::testing {
namespace {

using drivers::DeviceState;

class TcpDriver : public ::testing::Test {
 protected:
  void SetUp() override {
    server = TestServer::tcp();
    ASSERT_TRUE(server->start());
    settings = fast_settings(TcpBus{"127.0.0.1", server->port()});
  }
  void TearDown() override {
    if (driver) driver->stop();
  }
  ModbusDriver& make() {
    driver = std::make_unique<ModbusDriver>("io", with_units(settings));
    return *driver;
  }
  void start() { driver->start(loop.io, rec); }

  // Declaration order is teardown order reversed: the driver stops before the loop and the
  // recorder it delivers to go away.
  std::unique_ptr<TestServer> server;
  ModbusSettings settings;
  EventRecorder rec;
  LoopThread loop;
  std::unique_ptr<ModbusDriver> driver;
};

struct TypeCase {
  ValueType type;
  WordOrder order;
  std::vector<std::uint16_t> words;
  double value;
};

const std::vector<TypeCase> kTypes = {
    {ValueType::u16, WordOrder::ABCD, {0xabcd}, 0xabcd},
    {ValueType::u16, WordOrder::BADC, {0xcdab}, 0xabcd},
    {ValueType::s16, WordOrder::ABCD, {0x8000}, -32768},
    {ValueType::s16, WordOrder::DCBA, {0xfeff}, -2},
    {ValueType::u32, WordOrder::ABCD, {0x1234, 0x5678}, 0x12345678},
    {ValueType::u32, WordOrder::CDAB, {0x5678, 0x1234}, 0x12345678},
    {ValueType::u32, WordOrder::BADC, {0x3412, 0x7856}, 0x12345678},
    {ValueType::u32, WordOrder::DCBA, {0x7856, 0x3412}, 0x12345678},
    {ValueType::s32, WordOrder::ABCD, {0xfffe, 0x7960}, -100000},
    {ValueType::s32, WordOrder::CDAB, {0x7960, 0xfffe}, -100000},
    {ValueType::f32, WordOrder::ABCD, {0x4049, 0x0fdb}, double(3.14159274f)},
    {ValueType::f32, WordOrder::CDAB, {0x0fdb, 0x4049}, double(3.14159274f)},
    {ValueType::f32, WordOrder::BADC, {0x4940, 0xdb0f}, double(3.14159274f)},
    {ValueType::f32, WordOrder::DCBA, {0xdb0f, 0x4940}, double(3.14159274f)},
    {ValueType::u64, WordOrder::ABCD, {0x0000, 0x0001, 0x0000, 0x0002}, 4294967298.0},
    {ValueType::u64, WordOrder::CDAB, {0x0002, 0x0000, 0x0001, 0x0000}, 4294967298.0},
    {ValueType::s64, WordOrder::ABCD, {0xffff, 0xffff, 0xffff, 0xff9c}, -100},
    {ValueType::f64, WordOrder::ABCD, {0xc05e, 0xdd2f, 0x1a9f, 0xbe77}, -123.456},
    {ValueType::f64, WordOrder::CDAB, {0xbe77, 0x1a9f, 0xdd2f, 0xc05e}, -123.456},
    {ValueType::f64, WordOrder::BADC, {0x5ec0, 0x2fdd, 0x9f1a, 0x77be}, -123.456},
    {ValueType::f64, WordOrder::DCBA, {0x77be, 0x9f1a, 0x2fdd, 0x5ec0}, -123.456},
};

TEST_F(TcpDriver, ReadsEveryTypeAndWordOrderFromHandWrittenRegisters) {
  for (std::size_t i = 0; i < kTypes.size(); ++i) {
    const int address = int(i) * 10;  // spaced beyond the gap: one request per channel too
    server->set_holding(address, kTypes[i].words);
    settings.channels.push_back(input("v" + std::to_string(i), 1, Table::holding, address, kTypes[i].type,
                                      kTypes[i].order));
  }
  auto& d = make();
  std::vector<drivers::ChannelId> ids;
  for (std::size_t i = 0; i < kTypes.size(); ++i) ids.push_back(bound(d.bind_input("v" + std::to_string(i))));
  start();
  for (std::size_t i = 0; i < kTypes.size(); ++i)
    EXPECT_TRUE(rec.wait_value(ids[i], kTypes[i].value))
        << to_string(kTypes[i].type) << " " << to_string(kTypes[i].order) << " got "
        << rec.locked([&] { return rec.last.count(ids[i]) ? rec.last[ids[i]] : -1.0; });
}

TEST_F(TcpDriver, ReadsCoilsDiscreteInputsInputRegistersBitsAndScale) {
  server->set_coil(3, true);
  server->set_discrete(4, true);
  server->set_input(5, {1234});
  server->set_input(6, {0x0010});
  settings.channels = {input("coil", 1, Table::coil, 3), input("disc", 1, Table::discrete, 4),
                       input("temp", 1, Table::input, 5), input("flag", 1, Table::input, 6)};
  settings.channels[2].scale = 0.1;
  settings.channels[2].offset = -20;
  settings.channels[3].bit = 4;
  settings.channels[3].type = ValueType::boolean;
  auto& d = make();
  const auto coil = bound(d.bind_input("coil")), disc = bound(d.bind_input("disc"));
  const auto temp = bound(d.bind_input("temp")), flag = bound(d.bind_input("flag"));
  start();
  EXPECT_TRUE(rec.wait_value(coil, 1));
  EXPECT_TRUE(rec.wait_value(disc, 1));
  EXPECT_TRUE(rec.wait([&] { return rec.last.count(temp) && std::abs(rec.last[temp] - 103.4) < 1e-9; }));
  EXPECT_TRUE(rec.wait_value(flag, 1));
  server->set_input(6, {0x00ef});  // every bit but 4
  EXPECT_TRUE(rec.wait_value(flag, 0));
}

TEST_F(TcpDriver, NeighbouringInputsAreReadInMergedRequests) {
  for (int a = 0; a < 10; ++a) settings.channels.push_back(input("r" + std::to_string(a), 1, Table::holding, a));
  settings.channels.push_back(input("far", 1, Table::holding, 100));
  settings.channels.push_back(input("c0", 1, Table::coil, 0));
  settings.channels.push_back(input("c1", 1, Table::coil, 20));
  auto& d = make();
  for (const auto& c : settings.channels) bound(d.bind_input(c.name));
  start();
  EXPECT_EQ(d.planned_reads(), 3u);
  ASSERT_TRUE(eventually([&] { return server->requests(3) >= 20 && server->requests(1) >= 10; }));
  const std::set<std::tuple<int, int, int>> expected = {{1, 0, 21}, {3, 0, 10}, {3, 100, 1}};
  EXPECT_EQ(server->read_shapes(), expected);
}

TEST_F(TcpDriver, TheInputsOfOneReplyArriveAsOneBatch) {
  for (int a = 0; a < 6; ++a) {
    server->set_holding(a, {std::uint16_t(100 + a)});
    settings.channels.push_back(input("r" + std::to_string(a), 1, Table::holding, a));
  }
  auto& d = make();
  std::vector<drivers::ChannelId> ids;
  for (const auto& c : settings.channels) ids.push_back(bound(d.bind_input(c.name)));
  start();
  ASSERT_EQ(d.planned_reads(), 1u);
  ASSERT_TRUE(rec.wait_value(ids[5], 105));
  // The first reply delivers all six together (one propagation in the daemon), not one by one.
  EXPECT_EQ(rec.locked([&] { return rec.batches.front(); }), 6u);
  server->set_holding(2, {7});
  server->set_holding(4, {9});
  ASSERT_TRUE(rec.wait([&] { return rec.last[ids[2]] == 7 && rec.last[ids[4]] == 9; }));
  // Later replies: only the changes, still together (the two registers change in one reply
  // unless the poll fell between the two set_holding calls: then two batches of one).
  const auto sizes = rec.locked([&] { return rec.batches; });
  std::size_t after_first = 0;
  for (std::size_t i = 1; i < sizes.size(); ++i) after_first += sizes[i];
  EXPECT_EQ(after_first, 2u);
}

TEST_F(TcpDriver, OutputsAreWrittenOnChangeOnly) {
  settings.channels = {output("a", 1, Table::holding, 10), output("lamp", 1, Table::coil, 2)};
  auto& d = make();
  const auto a = bound(d.bind_output("a")), lamp = bound(d.bind_output("lamp"));
  start();
  d.write(a, 5);
  d.flush();
  ASSERT_TRUE(eventually([&] { return server->holding(10) == 5; }));
  for (int i = 0; i < 20; ++i) {
    d.write(a, 5);
    d.flush();
  }
  d.write(lamp, 1);  // queued after the repeats: once it lands, they were looked at
  d.flush();
  ASSERT_TRUE(eventually([&] { return server->coil(2); }));
  EXPECT_EQ(server->requests(6), 1u);
  EXPECT_EQ(server->requests(5), 1u);
  EXPECT_EQ(d.counters().writes_out, 2u);
}

TEST_F(TcpDriver, LatestValueEndsOnTheDeviceAfterABurst) {
  settings.channels = {output("a", 1, Table::holding, 10, ValueType::u16, 50ms)};
  auto& d = make();
  const auto a = bound(d.bind_output("a"));
  start();
  for (int i = 1; i <= 1000; ++i) {  // a change set each
    d.write(a, i);
    d.flush();
  }
  ASSERT_TRUE(eventually([&] { return server->holding(10) == 1000; }));
  EXPECT_LT(server->requests(6), 1000u);  // coalesced, not replayed
}

TEST_F(TcpDriver, WritesMultiRegisterValuesAndSingleBits) {
  server->set_holding(20, {0x00f0});
  settings.channels = {output("f", 1, Table::holding, 10, ValueType::f32), output("bit3", 1, Table::holding, 20)};
  settings.channels[0].word_order = WordOrder::CDAB;
  settings.channels[1].bit = 3;
  settings.channels[1].type = ValueType::boolean;
  auto& d = make();
  const auto f = bound(d.bind_output("f")), b = bound(d.bind_output("bit3"));
  start();
  d.write(f, 1.5);
  d.write(b, 1);
  d.flush();
  ASSERT_TRUE(eventually([&] { return server->holding(11) == 0x3fc0 && server->holding(20) == 0x00f8; }));
  EXPECT_EQ(server->holding(10), 0x0000);
  EXPECT_EQ(server->requests(16), 1u);  // one write of both words
  EXPECT_EQ(server->requests(22), 1u);  // masked: the other bits stay the device's
  d.write(b, 0);
  d.flush();
  EXPECT_TRUE(eventually([&] { return server->holding(20) == 0x00f0; }));
}

TEST_F(TcpDriver, AdjacentOutputsShareOneWrite) {
  settings.channels = {output("a", 1, Table::holding, 10), output("b", 1, Table::holding, 11),
                       output("c", 1, Table::holding, 12)};
  auto& d = make();
  std::vector<drivers::ChannelId> ids;
  for (const auto& c : settings.channels) ids.push_back(bound(d.bind_output(c.name)));
  // Written before start: they wait and go out together.
  for (std::size_t i = 0; i < ids.size(); ++i) d.write(ids[i], double(i + 1));
  start();
  ASSERT_TRUE(eventually([&] { return server->holding(12) == 3; }));
  EXPECT_EQ(server->holding(10), 1);
  EXPECT_EQ(server->holding(11), 2);
  EXPECT_EQ(server->requests(16), 1u);
}

TEST_F(TcpDriver, ServerRestartLosesNoWritesAndOutputsAreWrittenAgain) {
  settings.channels = {output("a", 1, Table::holding, 30), output("lamp", 1, Table::coil, 5),
                       input("in", 1, Table::holding, 0)};
  auto& d = make();
  const auto a = bound(d.bind_output("a")), lamp = bound(d.bind_output("lamp")), in = bound(d.bind_input("in"));
  start();
  d.write(a, 7);
  d.write(lamp, 1);
  d.flush();
  ASSERT_TRUE(eventually([&] { return server->holding(30) == 7 && server->coil(5); }));
  ASSERT_TRUE(rec.wait_state(DeviceState::online));

  server->stop();
  ASSERT_TRUE(rec.wait_state(DeviceState::offline));
  d.write(a, 8);  // while the device is away
  d.flush();
  server->clear();  // it comes back having forgotten everything
  server->set_holding(0, {99});
  ASSERT_TRUE(server->start());

  EXPECT_TRUE(eventually([&] { return server->holding(30) == 8; }));
  EXPECT_TRUE(eventually([&] { return server->coil(5); }));  // unchanged, but written again
  EXPECT_TRUE(rec.wait_value(in, 99));
  EXPECT_TRUE(rec.wait_state(DeviceState::online));
  EXPECT_GE(d.counters().reconnects, 1u);
  EXPECT_GE(rec.locked([&] { return rec.stale[in]; }), 1);
}

// flush() ends a change set: nothing is written before it, and the set goes out in as few
// requests as it can: outputs at 10 and 12 with 11 unchanged in between are one write of
// 10..12 (11 written again with the value it has).
TEST_F(TcpDriver, AChangeSetWaitsForFlushAndGoesOutInOneRequest) {
  settings.channels = {output("a", 1, Table::holding, 10), output("b", 1, Table::holding, 11),
                       output("c", 1, Table::holding, 12)};
  auto& d = make();
  const auto a = bound(d.bind_output("a")), b = bound(d.bind_output("b")), c = bound(d.bind_output("c"));
  start();
  d.write(a, 1);
  d.write(b, 2);
  d.write(c, 3);
  d.flush();
  ASSERT_TRUE(eventually([&] { return server->holding(12) == 3; }));
  d.write(a, 4);
  d.write(c, 6);
  std::this_thread::sleep_for(50ms);  // staged, not sent: the set is not complete yet
  EXPECT_EQ(server->holding(10), 1);
  d.flush();
  ASSERT_TRUE(eventually([&] { return server->holding(12) == 6; }));
  EXPECT_EQ(server->holding(10), 4);
  const auto writes = server->writes();
  ASSERT_EQ(writes.size(), 2u);
  EXPECT_EQ(writes[1].function, 16);
  EXPECT_EQ(writes[1].address, 10);
  EXPECT_EQ(writes[1].values, (std::vector<std::uint16_t>{4, 2, 6}));
}

// Issue 13: a restarted server first received the old value, then the latest 7 ms later. Writes
// made while it is away keep only the latest; after the restart that is the one it receives.
TEST_F(TcpDriver, ARestartedServerReceivesOnlyTheLatestValue) {
  settings.channels = {output("a", 1, Table::holding, 30), input("in", 1, Table::holding, 0)};
  auto& d = make();
  const auto a = bound(d.bind_output("a"));
  bound(d.bind_input("in"));
  start();
  d.write(a, 7);
  d.flush();
  ASSERT_TRUE(eventually([&] { return server->holding(30) == 7; }));
  server->stop();
  ASSERT_TRUE(rec.wait_state(DeviceState::offline));
  const auto killed = std::chrono::steady_clock::now();
  for (std::uint16_t v : {8, 9, 10}) {  // three turns while it is away
    d.write(a, v);
    d.flush();
  }
  server->clear();
  ASSERT_TRUE(server->start());
  ASSERT_TRUE(eventually([&] { return server->holding(30) == 10; }));
  ASSERT_TRUE(rec.wait_state(DeviceState::online));
  std::vector<std::uint16_t> after;
  for (const auto& [t, v] : server->holding_writes(30))
    if (t > killed) after.push_back(v);
  EXPECT_EQ(after, (std::vector<std::uint16_t>{10}));
}

// After a reconnect the first answer delivers every input, unchanged ones too: the daemon marks
// a value fresh only by a sample newer than the outage.
TEST_F(TcpDriver, TheFirstAnswerAfterAReconnectDeliversEveryInputEvenUnchanged) {
  server->set_holding(0, {5});
  settings.channels = {input("in", 1, Table::holding, 0)};
  auto& d = make();
  const auto in = bound(d.bind_input("in"));
  start();
  ASSERT_TRUE(rec.wait_value(in, 5));
  server->stop();
  ASSERT_TRUE(rec.wait_state(DeviceState::offline));
  ASSERT_TRUE(server->start());
  EXPECT_TRUE(rec.wait([&] { return rec.samples[in] == 2; }));
  EXPECT_EQ(rec.locked([&] { return rec.history[in]; }), (std::vector<double>{5, 5}));
  EXPECT_EQ(rec.locked([&] { return rec.stale[in]; }), 1);
}

// Issue 13, point 6: a merged read spanning addresses the unit refuses (exception 02) is split
// until they are found; each refused channel is reported once by unit, table, address and name,
// stays unknown (no sample, no stale) and is asked again with backoff; the rest keeps its rate.
TEST_F(TcpDriver, ARefusedMergedReadIsSplitUntilTheRefusedChannelsStandAlone) {
  settings.reconnect.max = 2000ms;  // the refused ones are asked at most every 2 s in the end
  for (int a = 100; a < 108; ++a) {
    server->set_holding(a, {std::uint16_t(a)});
    settings.channels.push_back(input("r" + std::to_string(a), 1, Table::holding, a));
  }
  server->refuse(Table::holding, 103, 103);
  server->refuse(Table::holding, 106, 106);
  auto& d = make();
  std::map<int, drivers::ChannelId> id;
  for (int a = 100; a < 108; ++a) id[a] = bound(d.bind_input("r" + std::to_string(a)));
  start();
  for (int a : {100, 101, 102, 104, 105, 107}) EXPECT_TRUE(rec.wait_value(id[a], a)) << a;
  ASSERT_TRUE(eventually([&] { return d.refused_channels().size() == 2; }));
  EXPECT_EQ(d.refused_channels(), (std::vector<std::string>{"r103", "r106"}));
  EXPECT_TRUE(rec.wait([&] { return rec.faults.size() >= 2; }));
  EXPECT_EQ(rec.faults_with("holding 103 (channel 'r103')"), 1u);
  EXPECT_EQ(rec.faults_with("holding 106 (channel 'r106')"), 1u);
  EXPECT_EQ(rec.faults_with("unit 1 refuses to read"), 2u);
  EXPECT_EQ(rec.faults_with("Illegal data address"), 2u) << rec.locked([&] { return rec.faults.front(); });
  EXPECT_EQ(d.state(), DeviceState::degraded);
  // The good channels keep their poll rate while the refused ones back off: by the time the
  // good ones have been read 100 more times, a refused one was asked a handful of times.
  const auto good_before = server->reads_of(3, 104, 2);
  ASSERT_TRUE(eventually([&] { return server->reads_of(3, 104, 2) >= good_before + 100; }, std::chrono::seconds(30)));
  EXPECT_LE(server->reads_of(3, 103, 1) * 4, server->reads_of(3, 104, 2)) << "refused 103 asked too often";
  // Never read: no value, no stale. Reported once, however often it was asked since.
  EXPECT_EQ(rec.locked([&] { return rec.samples.count(id[103]) + rec.stale.count(id[103]); }), 0u);
  EXPECT_EQ(rec.faults_with("channel 'r103'"), 1u);
  // The unit gets the address (reconfigured): it is read at its next backoff probe.
  server->accept(Table::holding, 103);
  EXPECT_TRUE(rec.wait_value(id[103], 103));
  EXPECT_TRUE(eventually([&] { return d.refused_channels() == std::vector<std::string>{"r106"}; }));
}

// Every new fault is logged even when the device is already degraded: unit 2 stops answering
// while unit 1 refuses a channel (degraded already: the state alone would say nothing).
TEST_F(TcpDriver, ANewFaultIsReportedWhileTheDeviceIsAlreadyDegraded) {
  settings.response_timeout = 100ms;
  settings.channels = {input("one", 1, Table::holding, 0), input("gone", 1, Table::holding, 50),
                       input("two", 2, Table::holding, 1)};
  server->refuse(Table::holding, 50, 50);
  auto& d = make();
  bound(d.bind_input("one"));
  bound(d.bind_input("gone"));
  const auto two = bound(d.bind_input("two"));
  start();
  ASSERT_TRUE(rec.wait_value(two, 0));
  ASSERT_TRUE(eventually([&] { return d.refused_channels().size() == 1; }));
  ASSERT_TRUE(rec.wait_state(DeviceState::degraded));
  const auto states_before = rec.locked([&] { return rec.states.size(); });
  server->silence_unit(2);
  EXPECT_TRUE(rec.wait([&] {
    for (const auto& f : rec.faults)
      if (f.find("unit 2") != std::string::npos) return true;
    return false;
  })) << d.reason();
  EXPECT_EQ(d.state(), DeviceState::degraded);
  EXPECT_EQ(rec.locked([&] { return rec.states.size(); }), states_before);  // no state event said it
  EXPECT_EQ(rec.faults_with("channel 'gone'"), 1u);
}

TEST_F(TcpDriver, ExceptionResponseDegradesButOtherChannelsKeepFlowing) {
  server->set_holding(1, {11});
  settings.channels = {input("ok", 1, Table::holding, 1), input("missing", 1, Table::holding, 5000)};
  auto& d = make();
  const auto ok = bound(d.bind_input("ok"));
  bound(d.bind_input("missing"));
  start();
  EXPECT_TRUE(rec.wait_value(ok, 11));
  EXPECT_TRUE(rec.wait_state(DeviceState::degraded));
  EXPECT_TRUE(eventually([&] { return d.units().at(0).exceptions >= 2; }));
  server->set_holding(1, {12});
  EXPECT_TRUE(rec.wait_value(ok, 12));
  EXPECT_NE(d.reason().find("unit 1 refused a request"), std::string::npos) << d.reason();
  EXPECT_NE(d.reason().find("io"), std::string::npos);
  EXPECT_GT(d.counters().errors, 0u);
}

TEST_F(TcpDriver, SilentUnitGoesOfflineWhileTheOtherKeepsAnswering) {
  server->silence_unit(2);
  settings.channels = {input("one", 1, Table::holding, 0), input("two", 2, Table::holding, 1)};
  settings.response_timeout = 100ms;
  auto& d = make();
  const auto one = bound(d.bind_input("one"));
  const auto two = bound(d.bind_input("two"));
  start();
  EXPECT_TRUE(eventually([&] { return unit_state(d, 2) == DeviceState::offline && unit_state(d, 1) == DeviceState::online; }));
  EXPECT_TRUE(rec.wait_state(DeviceState::degraded));
  for (std::uint16_t v = 1; v <= 5; ++v) {  // unit 1 is served all along
    server->set_holding(0, {v});
    EXPECT_TRUE(rec.wait_value(one, v));
  }
  EXPECT_FALSE(rec.locked([&] { return rec.last.count(two) > 0; }));
  server->set_holding(1, {77});
  server->answer_unit(2);  // it comes back: found at its next backoff probe
  EXPECT_TRUE(rec.wait_value(two, 77));
  EXPECT_TRUE(rec.wait_state(DeviceState::online));
}

TEST_F(TcpDriver, SlowServerBeyondTheTimeoutIsOfflineAndRecoversWhenItSpeedsUp) {
  server->set_holding(0, {1});
  settings.channels = {input("v", 1, Table::holding, 0)};
  settings.response_timeout = 100ms;
  server->set_delay(250ms);
  auto& d = make();
  const auto v = bound(d.bind_input("v"));
  start();
  EXPECT_TRUE(eventually([&] { return d.units().at(0).failures >= 3; }));
  EXPECT_EQ(d.state(), DeviceState::offline);
  server->set_delay(20ms);  // slow, but within the timeout; late answers must not be mistaken
  server->set_holding(0, {42});
  EXPECT_TRUE(rec.wait_value(v, 42)) << d.reason() << " failures " << d.units().at(0).failures << " reqs " << server->total_requests();
  EXPECT_TRUE(rec.wait_state(DeviceState::online));
  server->set_holding(0, {43});
  EXPECT_TRUE(rec.wait_value(v, 43));
}

TEST_F(TcpDriver, NoServerIsOfflineWithTheReasonThenConnects) {
  const int port = server->port();
  server->stop();
  settings.channels = {input("v", 1, Table::holding, 0)};
  auto& d = make();
  const auto v = bound(d.bind_input("v"));
  start();
  ASSERT_TRUE(eventually([&] { return d.counters().errors >= 2; }));
  EXPECT_EQ(d.state(), DeviceState::offline);
  EXPECT_NE(d.reason().find("127.0.0.1:" + std::to_string(port)), std::string::npos) << d.reason();
  server->set_holding(0, {5});
  ASSERT_TRUE(server->start());
  EXPECT_TRUE(rec.wait_value(v, 5));
  EXPECT_TRUE(rec.wait_state(DeviceState::online));
}

TEST_F(TcpDriver, StopFlushesTheLatestValueDespiteMinPeriod) {
  settings.channels = {output("a", 1, Table::holding, 10, ValueType::u16, 10000ms)};
  auto& d = make();
  const auto a = bound(d.bind_output("a"));
  start();
  d.write(a, 1);
  d.flush();
  ASSERT_TRUE(eventually([&] { return server->holding(10) == 1; }));
  d.write(a, 2);  // throttled for 10 s (staged: stop() flushes it)
  d.stop();
  EXPECT_EQ(server->holding(10), 2);
  EXPECT_EQ(d.state(), DeviceState::offline);
}

TEST_F(TcpDriver, BindErrorsNameTheDeviceChannelAndValidChoices) {
  settings.channels = {input("in1", 1, Table::holding, 0), output("out1", 1, Table::coil, 0)};
  auto& d = make();
  const auto r = d.bind_input("nope");
  ASSERT_TRUE(std::holds_alternative<std::string>(r));
  EXPECT_EQ(std::get<std::string>(r), "device 'io': no input channel 'nope'; inputs: in1");
  const auto w = d.bind_input("out1");
  ASSERT_TRUE(std::holds_alternative<std::string>(w));
  EXPECT_EQ(std::get<std::string>(w), "device 'io': channel 'out1' (unit 1 coil 0) is an output, not an input; "
                                      "inputs: in1");
}

TEST_F(TcpDriver, ChannelsListEveryChannelWithItsDetail) {
  settings.channels = {input("f", 2, Table::holding, 100, ValueType::f32, WordOrder::CDAB),
                       output("lamp", 1, Table::coil, 3), input("t", 1, Table::input, 7, ValueType::s16)};
  settings.channels[2].scale = 0.1;
  settings.channels[2].offset = -40;
  auto& d = make();
  const auto list = d.channels();
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[2].detail, "unit 1 input 7 s16 x0.1 -40");
  EXPECT_EQ(list[0].name, "f");
  EXPECT_EQ(list[0].direction, drivers::Direction::input);
  EXPECT_EQ(list[0].detail, "unit 2 holding 100 f32 CDAB");
  EXPECT_EQ(list[1].detail, "unit 1 coil 3");
  EXPECT_EQ(list[1].direction, drivers::Direction::output);
}

TEST_F(TcpDriver, FactoryMakesADriverBehindTheContract) {
  settings.channels = {input("v", 1, Table::holding, 0)};
  server->set_holding(0, {3});
  auto d = make_modbus_driver("io", with_units(settings));
  const auto v = bound(d->bind_input("v"));
  d->start(loop.io, rec);
  EXPECT_TRUE(rec.wait_value(v, 3));
  d->stop();
  EXPECT_EQ(d->state(), DeviceState::offline);
}

}  // namespace
}  // namespace pb::modbus::testing
