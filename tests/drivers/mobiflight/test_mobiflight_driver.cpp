// The mobiflight driver against its sim twin: a board simulated in process on a pseudo-terminal's
// master side, speaking the firmware's protocol (boot message on open, no input before
// kGetConfig, the 96-byte command buffer). The driver's real serial port, framing and
// handshake run; the edges: power-on, the first packet, upload only when the config differs,
// unplug/replug, a board reset, a reload that keeps the port, stop, garbage, silence.
#include "drivers/mobiflight/mobiflight_driver.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include <boost/asio/io_context.hpp>
#include <filesystem>
#include <functional>

#include "drivers/mobiflight/session_pool.hpp"
#include "drivers/mobiflight/twin/board_twin.hpp"
#include "support/run_loop.hpp"
#include "support/settings_parse.hpp"
#include "support/test_dir.hpp"
#include "support/driver_events.hpp"

namespace pb::mobiflight {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;

using Recorder = pb::test::DriverRecorder;

ChannelId id(const drivers::BindResult& r) { return pb::test::bound_channel(r); }

std::vector<BoardEntry> entries(const std::string& board_yaml) {
  auto p = test::parse_settings("driver: mobiflight\nport: /dev/x\nboard:\n" + board_yaml, "devices.mega",
                                parse_mobiflight_settings);
  EXPECT_TRUE(p.settings) << p.messages;
  return p.settings ? *p.settings->board : std::vector<BoardEntry>{};
}

struct MobiFlightDriverTest : ::testing::Test {
  boost::asio::io_context loop;
  std::filesystem::path dir;
  Recorder rec;

  MobiFlightDriverTest() {
    dir = test::test_dir_path("pb-mf");
    std::filesystem::create_directories(dir);
  }
  ~MobiFlightDriverTest() override {
    // Sessions a test left parked are closed with `loop` (the pool is a service of it).
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }

  BoardTwin::Options twin_options(const std::string& config, const std::string& serial = "SN-TWN-001") {
    BoardTwin::Options o;
    o.link = (dir / ("ttyACM-" + serial)).string();
    o.serial = serial;
    o.config = config;
    return o;
  }
  MobiFlightSettings settings(const BoardTwin& twin) {
    MobiFlightSettings s;
    s.port = twin.link();
    s.boot_wait = 500ms;
    s.reply_timeout = 300ms;
    s.keepalive = 60s;
    s.reconnect.first = 20ms;
    s.reconnect.max = 100ms;
    return s;
  }
  bool run_until(const std::function<bool()>& done, std::chrono::milliseconds limit = 5000ms) {
    return test::run_loop_until(loop, done, limit, 2ms);
  }
  // Runs the loop until `drv` is online (a failure, with the last reason, after 5 s).
  ::testing::AssertionResult online(const MobiFlightDriver& drv) {
    if (run_until([&] { return drv.state() == DeviceState::online; })) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "not online: " << rec.last_reason();
  }
  ::testing::AssertionResult start_online(MobiFlightDriver& drv) {
    drv.start(loop, rec);
    return online(drv);
  }
  void settle(std::chrono::milliseconds d) {
    loop.restart();
    loop.run_for(d);
  }
};

TEST_F(MobiFlightDriverTest, PowerOnReadsTheBoardsOwnConfigThenItsInputsAndUploadsNothing) {
  BoardTwin twin(loop, twin_options("1.22.Btn1:3.13.Led1:"));
  MobiFlightDriver drv("mega", settings(twin));
  const auto btn = id(drv.bind_input("button.Btn1"));
  const auto led = id(drv.bind_output("output.Led1"));
  drv.write(led, 1);  // before start: kept, sent once the board is ready
  drv.start(loop, rec);
  EXPECT_EQ(drv.state(), DeviceState::offline);
  ASSERT_TRUE(online(drv));
  EXPECT_NE(rec.last_reason().find("board SN-TWN-001 (MobiFlight Mega 'MobiFlight Mega', firmware 3.1.1) on " + twin.link() +
                                   ", config as it was"),
            std::string::npos)
      << rec.last_reason();
  ASSERT_TRUE(run_until([&] { return twin.received(2).size() == 1; }));
  // Identify, read the config (before which the firmware sends no input), read the inputs, then outputs.
  EXPECT_EQ(twin.received(), (std::vector<std::string>{"9", "12", "23", "18,0", "2,0,255"}));
  EXPECT_EQ(twin.boots(), 2);  // power-on, and the reset when the port opened
  EXPECT_EQ(rec.values(btn), (std::vector<double>{0.0}));  // the trigger reported it released
  twin.press("Btn1");
  ASSERT_TRUE(run_until([&] { return rec.values(btn).size() == 2; }));
  EXPECT_EQ(rec.values(btn).back(), 1.0);
  twin.press("Btn1", false);
  ASSERT_TRUE(run_until([&] { return rec.values(btn).size() == 3; }));
  EXPECT_EQ(rec.values(btn).back(), 0.0);
  drv.stop();
}

TEST_F(MobiFlightDriverTest, UploadsTheBoardEntriesOnlyWhenTheyDiffer) {
  BoardTwin twin(loop, twin_options("1.22.Old:"));
  auto s = settings(twin);
  s.board = entries("  - { button: Btn1, pin: 22 }\n  - { output: Led1, pin: 13 }\n  - { servo: Servo1, pin: 9 }\n");
  {
    MobiFlightDriver drv("mega", s);
    id(drv.bind_input("button.Btn1"));
    drv.start(loop, rec);
    // Online, and the last command of the handshake (power saving off, written as it goes
    // ready) read by the board: the twin reads in its own handler, after the driver's.
    ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::online && twin.received(18).size() == 1; }))
        << rec.last_reason();
    EXPECT_NE(rec.last_reason().find("config uploaded"), std::string::npos);
    EXPECT_EQ(twin.eeprom(), "1.22.Btn1:3.13.Led1:6.9.Servo1:");
    EXPECT_EQ(twin.received(), (std::vector<std::string>{"9", "12", "13", "11,1.22.Btn1:3.13.Led1:6.9.Servo1:", "14", "16",
                                                         "12", "23", "18,0"}));
    drv.stop();
  }
  settle(20ms);
  twin.clear_received();
  MobiFlightDriver again("mega", s);
  ASSERT_TRUE(start_online(again));
  EXPECT_NE(rec.last_reason().find("config as it was"), std::string::npos);
  EXPECT_TRUE(twin.received(13).empty());  // nothing uploaded: it holds the same devices
  EXPECT_TRUE(twin.received(11).empty());
  again.stop();
}

TEST_F(MobiFlightDriverTest, ALongConfigGoesInChunksOfWholeEntries) {
  BoardTwin twin(loop, twin_options(""));
  auto s = settings(twin);
  std::string yaml, text;
  for (int i = 0; i < 12; ++i) {
    yaml += "  - { button: Button" + std::to_string(i) + ", pin: " + std::to_string(22 + i) + " }\n";
    text += "1." + std::to_string(22 + i) + ".Button" + std::to_string(i) + ":";
  }
  s.board = entries(yaml);
  MobiFlightDriver drv("mega", s);
  ASSERT_TRUE(start_online(drv));
  const auto chunks = twin.received(11);
  ASSERT_EQ(chunks.size(), 2u);
  for (const auto& c : chunks) EXPECT_LE(c.size(), 94u);
  EXPECT_EQ(twin.eeprom(), text);
  EXPECT_EQ(chunks[0].substr(3) + chunks[1].substr(3), text);
  drv.stop();
}

TEST_F(MobiFlightDriverTest, AConfigTheBoardRefusesLeavesItOfflineSayingWhy) {
  auto o = twin_options("");
  o.capacity = 20;  // an Uno-sized EEPROM, smaller still
  BoardTwin twin(loop, o);
  auto s = settings(twin);
  s.board = entries("  - { button: Btn1, pin: 22 }\n  - { button: Btn2, pin: 23 }\n");
  MobiFlightDriver drv("mega", s);
  drv.start(loop, rec);
  ASSERT_TRUE(run_until([&] { return rec.last_reason().find("refused its config") != std::string::npos; })) << rec.last_reason();
  EXPECT_EQ(drv.state(), DeviceState::offline);
  drv.stop();
}

TEST_F(MobiFlightDriverTest, EveryInputKind) {
  BoardTwin twin(loop, twin_options("8.24.26.1.Enc1:18.54.5.Pot1:12.8.9.10.2.Sh1:14.50.2.3.4.5.2.Mux1:"));
  MobiFlightDriver drv("mega", settings(twin));
  const auto enc = id(drv.bind_input("encoder.Enc1"));
  const auto up = id(drv.bind_input("encoder.Enc1.up"));
  const auto down = id(drv.bind_input("encoder.Enc1.down"));
  const auto pot = id(drv.bind_input("analog.Pot1"));
  const auto sh = id(drv.bind_input("inputshifter.Sh1.12"));
  const auto mux = id(drv.bind_input("diginmux.Mux1.15"));
  ASSERT_TRUE(start_online(drv));
  EXPECT_EQ(rec.values(enc), (std::vector<double>{0.0}));  // counted from 0, delivered at ready
  twin.turn("Enc1", 3);
  twin.turn("Enc1", -1, true);  // fast: still one detent
  twin.analog("Pot1", 512);
  twin.shifter("Sh1", 12, true);
  twin.mux("Mux1", 15, true);
  ASSERT_TRUE(run_until([&] { return rec.values(mux).size() == 1; }));
  EXPECT_EQ(rec.values(enc), (std::vector<double>{0, 1, 2, 3, 2}));
  EXPECT_EQ(rec.values(up), (std::vector<double>{0, 1, 0, 1, 0, 1, 0}));
  EXPECT_EQ(rec.values(down), (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(rec.values(pot), (std::vector<double>{512}));
  EXPECT_EQ(rec.values(sh), (std::vector<double>{1}));
  EXPECT_EQ(rec.values(mux), (std::vector<double>{1}));
  drv.stop();
}

TEST_F(MobiFlightDriverTest, TextOutputsAndNumbersOnDisplays) {
  BoardTwin twin(loop, twin_options("16.0.40.42.41.10.1.Com1:7.39.16.2.Lcd1:"));
  MobiFlightDriver drv("mega", settings(twin));
  const auto seg = id(drv.bind_text_output("segment.Com1"));
  const auto line1 = id(drv.bind_text_output("lcd.Lcd1.1"));
  const auto line2 = id(drv.bind_text_output("lcd.Lcd1.2"));
  ASSERT_TRUE(start_online(drv));
  drv.write_text(seg, "118.250");
  drv.write_text(line1, "COM1 118.250");
  drv.write_text(line2, "NAV1 113,90");
  ASSERT_TRUE(run_until([&] { return twin.lcd(0).has_value() && twin.segment(0, 0).has_value(); }));
  EXPECT_EQ(*twin.segment(0, 0), "  118250,8,255");
  EXPECT_EQ(*twin.lcd(0), "COM1 118.250    NAV1 113,90     ");  // one command for both lines
  EXPECT_EQ(twin.received(25).size(), 1u);
  drv.stop();
}

TEST_F(MobiFlightDriverTest, UnplugParksReplugRewritesEverything) {
  BoardTwin twin(loop, twin_options("1.22.Btn1:3.13.Led1:8.24.26.1.Enc1:"));
  MobiFlightDriver drv("mega", settings(twin));
  const auto led = id(drv.bind_output("output.Led1"));
  const auto enc = id(drv.bind_input("encoder.Enc1"));
  ASSERT_TRUE(start_online(drv));
  drv.write(led, 1);
  twin.turn("Enc1", 2);
  ASSERT_TRUE(run_until([&] { return twin.received(2).size() == 1 && rec.values(enc).size() == 3; }));
  twin.unplug();
  ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::offline; }));
  EXPECT_NE(rec.last_reason().find("port " + twin.link()), std::string::npos) << rec.last_reason();
  drv.write(led, 0.5);  // while it is away: kept
  settle(100ms);        // a few reopen attempts against a missing node
  EXPECT_EQ(drv.state(), DeviceState::offline);
  twin.replug();
  ASSERT_TRUE(online(drv));
  ASSERT_TRUE(run_until([&] { return twin.received(2).size() == 2; }));
  EXPECT_EQ(twin.received(2).back(), "2,0,128");   // the latest value, written again
  EXPECT_EQ(rec.values(enc).back(), 2.0);          // the count goes on from where it was
  EXPECT_GE(drv.counters().reconnects, 1u);
  drv.stop();
}

TEST_F(MobiFlightDriverTest, ABoardResetMidRunGoesOfflineThenComesBackWithItsOutputs) {
  BoardTwin twin(loop, twin_options("1.22.Btn1:6.9.Servo1:"));
  MobiFlightDriver drv("mega", settings(twin));
  const auto servo = id(drv.bind_output("servo.Servo1"));
  const auto btn = id(drv.bind_input("button.Btn1"));
  ASSERT_TRUE(start_online(drv));
  drv.write(servo, 90);
  ASSERT_TRUE(run_until([&] { return twin.received(4).size() == 1; }));
  const int opens = twin.opens();
  twin.reboot();  // its reset button: "17,OK;" unasked
  ASSERT_TRUE(run_until([&] { return rec.saw(DeviceState::offline, "restarted (boot message while ready)"); })) << rec.last_reason();
  ASSERT_TRUE(online(drv));
  ASSERT_TRUE(run_until([&] { return twin.received(4).size() == 2; }));
  EXPECT_EQ(twin.received(4).back(), "4,0,90");
  EXPECT_EQ(twin.opens(), opens);                  // the port stayed open
  EXPECT_EQ(rec.values(btn), (std::vector<double>{0.0, 0.0}));  // reported afresh after the reset
  EXPECT_EQ(rec.count(DeviceState::online), 2);
  drv.stop();
}

// A board that stops reading while values pour in (100,000 change sets, far more than the pty
// holds): the loop is never blocked (the twin shares it: a blocking write would hang this
// test), only the latest value per output waits while the port is full, and once the board
// reads again it ends on the latest of each.
TEST_F(MobiFlightDriverTest, AFullPortKeepsOnlyTheLatestValuePerOutputAndNeverBlocksTheLoop) {
  BoardTwin twin(loop, twin_options("3.13.Led1:6.9.Servo1:"));
  MobiFlightDriver drv("mega", settings(twin));
  const auto led = id(drv.bind_output("output.Led1"));
  const auto servo = id(drv.bind_output("servo.Servo1"));
  ASSERT_TRUE(start_online(drv));
  twin.set_reading(false);
  constexpr int kSets = 100000;
  for (int i = 0; i < kSets; ++i) {
    drv.write(led, (i % 255) / 255.0);
    drv.write(servo, i % 180);
    drv.flush();
    if (i % 1000 == 0) settle(1ms);  // the loop runs the driver's writer in between
  }
  drv.write(led, 1.0);
  drv.write(servo, 45);
  drv.flush();
  settle(50ms);
  twin.set_reading(true);
  ASSERT_TRUE(run_until([&] {
    return !twin.received(2).empty() && twin.received(2).back() == "2,0,255" && !twin.received(4).empty() &&
           twin.received(4).back() == "4,0,45";
  })) << twin.received(2).size() << " LED and " << twin.received(4).size() << " servo commands";
  EXPECT_LT(twin.received(2).size() + twin.received(4).size(), std::size_t(kSets) / 2)
      << "values were queued, not replaced, while the port was full";
  EXPECT_EQ(drv.state(), DeviceState::online);
  std::cout << "a full port: " << twin.received(2).size() + twin.received(4).size() << " commands delivered for "
            << 2 * kSets + 2 << " values written\n";
  drv.stop();
}

TEST_F(MobiFlightDriverTest, HandOverKeepsThePortOpenNoResetNoUpload) {
  BoardTwin twin(loop, twin_options(""));
  auto s = settings(twin);
  s.board = entries("  - { button: Btn1, pin: 22 }\n  - { output: Led1, pin: 13 }\n");
  auto first = std::make_unique<MobiFlightDriver>("mega", s);
  const auto led = id(first->bind_output("output.Led1"));
  ASSERT_TRUE(start_online(*first));
  first->write(led, 1);
  ASSERT_TRUE(run_until([&] { return twin.received(2).size() == 1; }));
  const int opens = twin.opens(), boots = twin.boots();
  first->hand_over();
  first.reset();
  twin.clear_received();
  // The next runtime's driver of the same port, in the same loop turn.
  MobiFlightDriver second("mega", s);
  const auto led2 = id(second.bind_output("output.Led1"));
  second.write(led2, 1);
  Recorder rec2;
  second.start(loop, rec2);
  ASSERT_TRUE(run_until([&] { return second.state() == DeviceState::online; })) << rec2.last_reason();
  EXPECT_EQ(twin.opens(), opens);
  EXPECT_EQ(twin.boots(), boots);
  EXPECT_TRUE(twin.received(13).empty());
  EXPECT_EQ(twin.received(), (std::vector<std::string>{"9", "12", "23", "18,0", "2,0,255"}));
  EXPECT_EQ(SessionPool::of(loop).size(), 0u);
  second.stop();
}

TEST_F(MobiFlightDriverTest, AHandOverNobodyClaimsClosesThePort) {
  BoardTwin twin(loop, twin_options("1.22.Btn1:"));
  MobiFlightDriver drv("mega", settings(twin));
  ASSERT_TRUE(start_online(drv));
  drv.hand_over();
  EXPECT_EQ(SessionPool::of(loop).size(), 1u);
  ASSERT_TRUE(run_until([&] { return !twin.port_open(); }));
  EXPECT_EQ(SessionPool::of(loop).size(), 0u);
}

TEST_F(MobiFlightDriverTest, ASessionParkedOnOneLoopIsNotSeenByAnotherAndClosesWithItsLoop) {
  BoardTwin twin(loop, twin_options("1.22.Btn1:"));
  auto other = std::make_unique<boost::asio::io_context>();
  {
    MobiFlightDriver drv("mega", settings(twin));
    drv.start(loop, rec);
    ASSERT_TRUE(online(drv));
    auto moved = std::make_unique<BoardSession>(*other, twin.link(), SessionTiming{});
    // A board session the other loop's pool holds for 10 s, then the loop is destroyed early.
    SessionPool::of(*other).park(std::move(moved), 10s);
    EXPECT_EQ(SessionPool::of(*other).size(), 1u);
    EXPECT_EQ(SessionPool::of(loop).size(), 0u);
    EXPECT_FALSE(SessionPool::of(loop).parked(twin.link()));
    drv.stop();
  }
  other.reset();  // the pool of `other` closes its session here, not at process exit (ASan checks)
  EXPECT_EQ(SessionPool::of(loop).size(), 0u);
}

TEST_F(MobiFlightDriverTest, StopSendsTheParkValuesThenClosesThePort) {
  BoardTwin twin(loop, twin_options("3.13.Led1:6.9.Servo1:"));
  MobiFlightDriver drv("mega", settings(twin));
  const auto led = id(drv.bind_output("output.Led1"));
  const auto servo = id(drv.bind_output("servo.Servo1"));
  ASSERT_TRUE(start_online(drv));
  drv.write(led, 1);
  drv.write(servo, 120);
  ASSERT_TRUE(run_until([&] { return twin.received(4).size() == 1; }));
  drv.write(led, 0);  // the daemon's park values, then stop() in the same turn
  drv.write(servo, 0);
  drv.stop();
  EXPECT_EQ(drv.state(), DeviceState::offline);
  EXPECT_EQ(rec.last_reason(), "device 'mega' (mobiflight): stopped");
  ASSERT_TRUE(run_until([&] { return twin.received(4).size() == 2; }));
  EXPECT_EQ(twin.received(2).back(), "2,0,0");
  EXPECT_EQ(twin.received(4).back(), "4,0,0");
  ASSERT_TRUE(run_until([&] { return !twin.port_open(); }));
}

TEST_F(MobiFlightDriverTest, GarbageMalformedAndOverlongLinesAreDroppedAndCounted) {
  BoardTwin twin(loop, twin_options("1.22.Btn1:"));
  MobiFlightDriver drv("mega", settings(twin));
  const auto btn = id(drv.bind_input("button.Btn1"));
  ASSERT_TRUE(start_online(drv));
  const auto before = drv.counters().dropped;
  twin.send_raw(std::string("\x01\xfe\xff garbage;\r\n", 14));
  twin.send_raw("7,Btn1;\r\n");          // a button without its state
  twin.send_raw("7,Btn1,9;\r\n");        // a state that is neither
  twin.send_raw("99,x;\r\n");            // not something a board sends
  twin.send_raw("10," + std::string(3000, 'x') + ";\r\n");  // overlong
  twin.send_raw("7,Btn1,0;\r\n");        // and then a good one
  ASSERT_TRUE(run_until([&] { return rec.values(btn).size() == 2; }));
  EXPECT_EQ(rec.values(btn).back(), 1.0);
  EXPECT_EQ(drv.counters().dropped - before, 5u);
  EXPECT_EQ(drv.state(), DeviceState::online);
  drv.stop();
}

TEST_F(MobiFlightDriverTest, ABoardThatNeverAnswersIsOfflineAndRetried) {
  BoardTwin twin(loop, twin_options("1.22.Btn1:"));
  twin.set_silent(true);
  MobiFlightDriver drv("mega", settings(twin));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until([&] { return rec.last_reason().find("no answer to kGetInfo (9;) in 3 tries of 300 ms") != std::string::npos; }))
      << rec.last_reason();
  EXPECT_EQ(drv.state(), DeviceState::offline);
  EXPECT_EQ(twin.received(9).size(), 3u);
  ASSERT_TRUE(run_until([&] { return twin.opens() >= 2; }));  // reopened with backoff
  twin.set_silent(false);
  ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::online; }, 10000ms)) << rec.last_reason();
  drv.stop();
}

TEST_F(MobiFlightDriverTest, ABoardThatStopsAnsweringIsLostAfterTwoKeepalives) {
  BoardTwin twin(loop, twin_options("1.22.Btn1:"));
  auto s = settings(twin);
  s.keepalive = 50ms;
  MobiFlightDriver drv("mega", s);
  ASSERT_TRUE(start_online(drv));
  ASSERT_TRUE(run_until([&] { return twin.received(9).size() >= 3; }));  // keepalives answered
  EXPECT_EQ(drv.state(), DeviceState::online);
  twin.set_silent(true);
  ASSERT_TRUE(run_until([&] { return rec.last_reason().find("stopped answering") != std::string::npos; })) << rec.last_reason();
  EXPECT_EQ(drv.state(), DeviceState::offline);
  drv.stop();
}

TEST_F(MobiFlightDriverTest, AMissingPortNamesItAndTheBoardEntriesCheckChannelsUpFront) {
  MobiFlightSettings s;
  s.port = (dir / "ttyNOPE").string();
  s.board = entries("  - { button: Btn1, pin: 22 }\n");
  MobiFlightDriver drv("mega", s);
  EXPECT_EQ(std::get<std::string>(drv.bind_input("button.Btn2")),
            "device 'mega' (mobiflight): channel 'button.Btn2': board: has no button named 'Btn2' (its buttons: Btn1)");
  EXPECT_NE(std::get<std::string>(drv.bind_output("lcd.L1")).find("takes text"), std::string::npos);
  drv.start(loop, rec);
  EXPECT_EQ(drv.state(), DeviceState::offline);
  EXPECT_EQ(rec.last_reason(), "device 'mega' (mobiflight): port " + s.port.value() + ": No such file or directory");
  drv.stop();
}

TEST_F(MobiFlightDriverTest, WithoutBoardEntriesAChannelTheBoardLacksDegradesNamingIt) {
  BoardTwin twin(loop, twin_options("1.22.Btn1:"));
  MobiFlightDriver drv("mega", settings(twin));
  id(drv.bind_input("button.Btn1"));
  id(drv.bind_output("servo.Flaps"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until([&] { return drv.state() == DeviceState::degraded; })) << rec.last_reason();
  EXPECT_NE(rec.last_reason().find("the board has no servo named 'Flaps' (it has: button Btn1)"), std::string::npos)
      << rec.last_reason();
  drv.stop();
}

TEST_F(MobiFlightDriverTest, MatchFindsTheBoardBySerialAndLeavesTheOtherForItsDevice) {
  const auto by_id = dir / "by-id";
  std::filesystem::create_directories(by_id);
  auto oa = twin_options("1.22.A:", "SN-AAA-001");
  oa.link = (by_id / "usb-Arduino_a-if00").string();
  auto ob = twin_options("1.22.B:", "SN-BBB-002");
  ob.link = (by_id / "usb-Arduino_b-if00").string();
  BoardTwin a(loop, oa), b(loop, ob);
  MobiFlightSettings s;
  s.match_serial = "SN-BBB-002";
  s.by_id_dir = by_id.string();
  s.boot_wait = 500ms;
  s.reply_timeout = 300ms;
  s.reconnect.first = 20ms;
  MobiFlightDriver drv_b("b", s);
  id(drv_b.bind_input("button.B"));
  ASSERT_TRUE(start_online(drv_b));
  EXPECT_NE(rec.last_reason().find("board SN-BBB-002"), std::string::npos);
  EXPECT_EQ(a.received(9).size(), 1u);  // asked who it is, then left alone...
  EXPECT_TRUE(a.received(12).empty());
  EXPECT_TRUE(a.port_open());           // ...and kept open for the device that wants it
  s.match_serial = "SN-AAA-001";
  MobiFlightDriver drv_a("a", s);
  Recorder rec_a;
  drv_a.start(loop, rec_a);
  ASSERT_TRUE(run_until([&] { return drv_a.state() == DeviceState::online; })) << rec_a.last_reason();
  EXPECT_EQ(a.opens(), 1);  // claimed without reopening: not reset again
  drv_a.stop();
  drv_b.stop();
}

TEST_F(MobiFlightDriverTest, MatchWithNoSuchBoardSaysWhatItFound) {
  const auto by_id = dir / "by-id";
  std::filesystem::create_directories(by_id);
  auto oa = twin_options("1.22.A:", "SN-AAA-001");
  oa.link = (by_id / "usb-Arduino_a-if00").string();
  BoardTwin a(loop, oa);
  MobiFlightSettings s;
  s.match_serial = "SN-ZZZ-999";
  s.by_id_dir = by_id.string();
  s.boot_wait = 500ms;
  s.reply_timeout = 300ms;
  MobiFlightDriver drv("z", s);
  drv.start(loop, rec);
  ASSERT_TRUE(run_until([&] { return rec.last_reason().find("no board with serial SN-ZZZ-999") != std::string::npos; }))
      << rec.last_reason();
  EXPECT_NE(rec.last_reason().find(oa.link + " is SN-AAA-001"), std::string::npos) << rec.last_reason();
  drv.stop();
}

}  // namespace
}  // namespace pb::mobiflight
