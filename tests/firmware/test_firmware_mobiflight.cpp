// The real MobiFlight firmware (3.1.1, built from ../shared by build_firmware.sh) in simavr
// (mf_board_sim: USART0 on a pty, pins driven and watched in simulated time), driven by the
// real `panelbridge run` and a fake X-Plane on 127.0.0.1: buttons, encoders at several speeds
// and an analog voltage arrive as datarefs (DREF); datarefs drive an LED's PWM, a servo's pulse,
// a stepper's steps, a MAX7219 7-segment module (decoded from DIN/CLK/CS) and an LCD (decoded
// from the PCF8574/HD44780 bytes on I2C); the config is uploaded only when it differs (also
// across a reload, which keeps the port open); unplug, replug and a board reset park what the
// board feeds and then resume; garbage, an overlong line and a board that stops answering.
// Every wait below is for an event, with a generous limit; nothing asserts how long it took.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "links/xplane/udp/fake_xplane.hpp"
#include "support/child_process.hpp"
#include "support/skip_or_fail.hpp"
#include "support/test_dir.hpp"
#include "support/wait_until.hpp"

extern char** environ;

namespace pb::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

bool wait_until(const std::function<bool()>& cond, std::chrono::milliseconds limit = 60s) {
  return test::wait_until(cond, limit, 20ms);
}

// The simulated board: mf_board_sim, spoken to line by line.
class BoardSim {
 public:
  BoardSim(const std::string& link, std::vector<std::string> watchers) {
    int in[2], out[2];
    if (::pipe(in) != 0 || ::pipe(out) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, in[0], 0);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    posix_spawn_file_actions_addclose(&fa, in[1]);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    std::vector<std::string> args = {PB_BOARD_SIM, "--elf", PB_FIRMWARE_ELF, "--link", link};
    args.insert(args.end(), watchers.begin(), watchers.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ) != 0) throw std::runtime_error("spawn mf_board_sim");
    posix_spawn_file_actions_destroy(&fa);
    ::close(in[0]);
    ::close(out[1]);
    to_ = in[1];
    from_ = out[0];
    // simavr's loader prints a few lines of its own first.
    for (std::string l; (l = line(60s)).rfind("ready", 0) != 0;)
      if (l.empty()) throw std::runtime_error("mf_board_sim did not start");
  }
  ~BoardSim() {
    [[maybe_unused]] ssize_t n = ::write(to_, "quit\n", 5);
    ::close(to_);
    int st = 0;
    for (int i = 0; i < 100 && waitpid(pid_, &st, WNOHANG) == 0; ++i) std::this_thread::sleep_for(10ms);
    if (waitpid(pid_, &st, WNOHANG) == 0) {
      ::kill(pid_, SIGKILL);
      waitpid(pid_, &st, 0);
    }
    ::close(from_);
  }
  // The answer to one command ("ok ..."), "" if none came (the test fails then).
  std::string cmd(const std::string& c, std::chrono::milliseconds limit = 120s) {
    const std::string l = c + "\n";
    [[maybe_unused]] ssize_t n = ::write(to_, l.data(), l.size());
    std::string answer = line(limit);
    EXPECT_EQ(answer.rfind("ok", 0), 0u) << c << " -> " << answer;
    return answer;
  }
  std::vector<double> numbers(const std::string& c) {
    std::istringstream in(cmd(c).substr(2));
    std::vector<double> out;
    for (double v; in >> v;) out.push_back(v);
    return out;
  }

 private:
  std::string line(std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    for (;;) {
      if (auto nl = buf_.find('\n'); nl != std::string::npos) {
        std::string l = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        return l;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return "";
      pollfd p{from_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return "";
      char b[512];
      const ssize_t n = ::read(from_, b, sizeof b);
      if (n <= 0) return "";
      buf_.append(b, static_cast<std::size_t>(n));
    }
  }
  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
  std::string buf_;
};

// A MAX7219's digit registers (D7 first) as text: '.' after a digit whose point is lit.
std::string seven_segment_text(const std::vector<double>& regs) {
  static const std::map<int, char> glyphs = {{0x7e, '0'}, {0x30, '1'}, {0x6d, '2'}, {0x79, '3'}, {0x33, '4'}, {0x5b, '5'},
                                             {0x5f, '6'}, {0x70, '7'}, {0x7f, '8'}, {0x7b, '9'}, {0x01, '-'}, {0x00, ' '}};
  std::string s;
  for (int d = 0; d < 8 && d < static_cast<int>(regs.size()); ++d) {
    const int v = static_cast<int>(regs[static_cast<std::size_t>(d)]);
    auto it = glyphs.find(v & 0x7F);
    s += it == glyphs.end() ? '?' : it->second;
    if (v & 0x80) s += '.';
  }
  return s;
}

const char* kBoard = R"(      - { button: Btn1, pin: 22 }
      - { encoder: Enc1, pins: [24, 26], type: 1 }
      - { analog: Pot1, pin: A0, sensitivity: 2 }
      - { output: Led1, pin: 13 }
      - { servo: Servo1, pin: 9 }
      - { stepper: St1, pins: [30, 31, 32, 33], home: 34 }
      - { segment: Com1, pins: { data: 40, clk: 41, cs: 42 }, digits: 8, brightness: 10 }
      - { lcd: Lcd1, address: 0x27, columns: 16, lines: 2 }
)";

struct FirmwareTest : ::testing::Test {
  fs::path dir;
  std::string link;
  std::unique_ptr<xplane::testing::FakeXPlane> xp;
  std::unique_ptr<BoardSim> board;
  std::unique_ptr<ChildProcess> daemon;

  void SetUp() override {
    // The firmware's source is ../shared's (the machine's); the packages are .ci/run's.
    const std::string missing = PB_FIRMWARE_MISSING;
    if (missing.find("the firmware source") != std::string::npos)
      PB_SKIP_LOUDLY("the firmware tests build the MobiFlight firmware from ../shared, which is missing here: " << missing);
    if (!missing.empty())
      PB_SKIP_OR_FAIL("the firmware tests need Debian packages that are missing here: "
                      << missing << " (apt-get install gcc-avr avr-libc arduino-core-avr simavr libsimavr-dev libelf-dev)");
    dir = test::test_dir_path("pb-fw");
    fs::create_directories(dir);
    link = (dir / "usb-Arduino_Mega_2560-if00").string();
    xp = std::make_unique<xplane::testing::FakeXPlane>();
    for (auto [name, v] : std::vector<std::pair<std::string, float>>{
             {"test/led", 0.5f}, {"test/servo", 90}, {"test/stepper", 0}, {"test/com1", 118250}})
      xp->set_value(name, v);
    board = std::make_unique<BoardSim>(link, std::vector<std::string>{"--servo", "9", "--pwm", "13", "--stepper", "30,31,32,33",
                                                                     "--max7219", "40,41,42", "--lcd", "0x27,16,2"});
    board->cmd("pin 34 0");  // the stepper's home switch: closed, so it homes at once
  }
  void TearDown() override {
    stop_daemon();
    board.reset();
    xp.reset();
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }

  std::string panel(const std::string& board_entries = kBoard, const std::string& extra_outputs = "") {
    return "panel: fw\n"
           "sim:\n"
           "  xplane: { host: 127.0.0.1, port: " + std::to_string(xp->port()) + ", rate_hz: 30, stale_after: 1 }\n"
           "devices:\n"
           "  mega:\n"
           "    driver: mobiflight\n"
           "    port: " + link + "\n"
           "    board:\n" + board_entries +
           "  gauges: { driver: sim, outputs: [lamp.btn] }\n"
           "inputs:\n"
           "  - { from: mega/button.Btn1, to: test/btn, mode: momentary }\n"
           "  - { from: mega/encoder.Enc1, to: test/enc }\n"
           "  - { from: mega/analog.Pot1, to: test/pot, calibrate: [[0, 0], [1023, 100]] }\n"
           "outputs:\n"
           "  - { from: test/led, to: mega/output.Led1 }\n"
           "  - { from: test/servo, to: mega/servo.Servo1 }\n"
           "  - { from: test/stepper, to: mega/stepper.St1 }\n"
           "  - { from: test/com1, to: mega/segment.Com1, format: \"%07.3f\", calibrate: [[0, 0], [1000000, 1000]] }\n"
           "  - { to: mega/lcd.Lcd1.1, format: \"COM1 {test/com1*0.001:%07.3f}\" }\n"
           "  - { to: mega/lcd.Lcd1.2, format: \"A,B;C/D {test/led:%.1f}\" }\n"
           "  - { from: test/btn, to: gauges/lamp.btn, park: -1 }\n" +
           extra_outputs;
  }
  fs::path write_panel(const std::string& text) {
    const auto p = dir / "panel.yaml";
    std::ofstream(p) << text;
    return p;
  }
  void start_daemon(const std::string& text) {
    const auto p = write_panel(text);
    daemon = std::make_unique<ChildProcess>(
        std::vector<std::string>{panelbridge_binary(), "run", "--config", p.string(), "--record", (dir / "rec.jsonl").string()});
  }
  void stop_daemon() {
    if (!daemon) return;
    daemon->signal(SIGTERM);
    EXPECT_EQ(daemon->wait(60s), 0) << daemon->err();
    daemon.reset();
  }
  std::string log() const { return daemon ? daemon->err() : ""; }
  // Occurrences of `text` in the daemon's log, from byte `from` on (a mark() taken earlier).
  int count_in_log(const std::string& text, std::size_t from = 0) const {
    const std::string l = log().substr(std::min(from, log().size()));
    int n = 0;
    for (auto p = l.find(text); p != std::string::npos; p = l.find(text, p + 1)) ++n;
    return n;
  }
  std::size_t mark() const { return log().size(); }
  bool online_times(int n) const { return count_in_log("device mega online") >= n; }
  // The last value X-Plane was sent for `name`, if any.
  std::optional<float> dref(const std::string& name) const {
    std::optional<float> v;
    for (const auto& d : xp->drefs())
      if (d.dataref == name) v = d.value;
    return v;
  }
  std::vector<double> lamp() const {
    std::vector<double> out;
    std::ifstream in(dir / "rec.jsonl");
    for (std::string l; std::getline(in, l);) {
      auto j = nlohmann::json::parse(l, nullptr, false);
      if (j.is_object() && j.value("channel", "") == "lamp.btn" && j.contains("value")) out.push_back(j["value"].get<double>());
    }
    return out;
  }
  std::string segment() { return seven_segment_text(board->numbers("max7219 0")); }
  std::string lcd() { return board->cmd("lcd").substr(3); }
  double duty() { return board->numbers("pwm").at(0); }
};

TEST_F(FirmwareTest, InputsOnThePinsArriveAsDatarefs) {
  start_daemon(panel());
  ASSERT_TRUE(wait_until([&] { return online_times(1); })) << log();
  ASSERT_TRUE(wait_until([&] { return dref("test/btn") == 0.0f; })) << "the trigger reports the released button";
  board->cmd("pin 22 0");  // pressed (the pin to ground)
  ASSERT_TRUE(wait_until([&] { return dref("test/btn") == 1.0f; }));
  board->cmd("pin 22 1");
  ASSERT_TRUE(wait_until([&] { return dref("test/btn") == 0.0f; }));

  // Encoder turns at three speeds: 50, 20 and 8 ms a detent (the last in the firmware's fast
  // mode: after six quick detents it sends "fast" events, still one per detent).
  ASSERT_TRUE(wait_until([&] { return dref("test/enc").has_value(); }));
  float count = *dref("test/enc");
  for (auto [detents, phase_us] : std::vector<std::pair<int, int>>{{5, 12500}, {-3, 12500}, {6, 5000}, {12, 2000}, {-12, 2000}}) {
    board->cmd("turn 24 26 " + std::to_string(detents) + " " + std::to_string(phase_us));
    count += static_cast<float>(detents);
    ASSERT_TRUE(wait_until([&] { return dref("test/enc") == count; }))
        << detents << " detents at " << phase_us << " us a phase: dataref " << dref("test/enc").value_or(-999) << ", expected " << count;
  }

  // 2.5 V on A0: half of the ADC's range, 0..100 after calibration.
  board->cmd("adc 0 2500");
  ASSERT_TRUE(wait_until([&] {
    auto v = dref("test/pot");
    return v && std::abs(*v - 50.0f) < 0.2f;
  })) << dref("test/pot").value_or(-1);
}

TEST_F(FirmwareTest, DatarefsShowOnTheOutputPins) {
  start_daemon(panel());
  ASSERT_TRUE(wait_until([&] { return online_times(1); })) << log();
  // The LED at 0.5: PWM 128/255 on pin 13.
  ASSERT_TRUE(wait_until([&] { return std::abs(duty() - 128.0 / 255.0) < 0.01; })) << board->cmd("pwm");
  // The servo at 90 degrees: the Servo library's 544..2400 us, measured on pin 9.
  ASSERT_TRUE(wait_until([&] { return std::abs(board->numbers("servo").at(0) - (544 + (2400 - 544) * 90 / 180.0)) < 4; }))
      << board->cmd("servo");
  // The stepper: 100 steps from home (AccelStepper's zeroing mid-sequence may cost the first
  // move a step or two: a real motor's too), then 200 more: exactly 200 steps on the coils.
  xp->set_value("test/stepper", 100);
  ASSERT_TRUE(wait_until([&] { return board->numbers("steps").at(0) > 90; })) << board->cmd("steps");
  const double before = board->numbers("idle 300").at(0);
  xp->set_value("test/stepper", 300);
  ASSERT_TRUE(wait_until([&] { return board->numbers("steps").at(0) != before; }));
  EXPECT_EQ(board->numbers("idle 300").at(0) - before, 200);
  xp->set_value("test/stepper", 50);
  ASSERT_TRUE(wait_until([&] { return board->numbers("steps").at(0) < before + 200; }));
  EXPECT_EQ(board->numbers("idle 300").at(0) - before, -50);
  // The frequency on the 7-segment module and the LCD.
  ASSERT_TRUE(wait_until([&] { return segment() == "  118.250"; })) << segment() << board->cmd("max7219 0");
  ASSERT_TRUE(wait_until([&] { return lcd() == "|COM1 118.250    |A,B;C/D 0.5     |"; })) << lcd();
  xp->set_value("test/com1", 121525);
  ASSERT_TRUE(wait_until([&] { return segment() == "  121.525"; })) << segment();
  // X-Plane silent: the values are stale, the displays show dashes (never the old number).
  xp->pause_data(true);
  ASSERT_TRUE(wait_until([&] { return segment() == "  ---.---"; })) << segment();
  ASSERT_TRUE(wait_until([&] { return lcd() == "|COM1 ---.---    |A,B;C/D --.-    |"; })) << lcd();
  xp->pause_data(false);
  ASSERT_TRUE(wait_until([&] { return segment() == "  121.525"; })) << segment();
}

TEST_F(FirmwareTest, TheConfigIsUploadedOnlyWhenItDiffers) {
  start_daemon(panel());
  ASSERT_TRUE(wait_until([&] { return online_times(1); })) << log();
  EXPECT_EQ(count_in_log("config uploaded"), 1) << log();
  stop_daemon();
  const auto opens = board->numbers("stats").at(0);

  // Started again: the port opens (the board resets, as a Mega does), nothing is uploaded.
  start_daemon(panel());
  ASSERT_TRUE(wait_until([&] { return online_times(1); })) << log();
  EXPECT_EQ(count_in_log("config uploaded"), 0) << log();
  EXPECT_EQ(count_in_log("config as it was"), 1) << log();
  EXPECT_EQ(board->numbers("stats").at(0), opens + 1);
  const auto boots = board->numbers("stats").at(1);

  // A reload with nothing changed keeps the port: no reset, no upload.
  daemon->signal(SIGHUP);
  ASSERT_TRUE(wait_until([&] { return online_times(2); })) << log();
  EXPECT_EQ(count_in_log("config uploaded"), 0) << log();
  EXPECT_EQ(board->numbers("stats"), (std::vector<double>{opens + 1, boots}));
  ASSERT_TRUE(wait_until([&] { return segment() == "  118.250"; })) << segment();

  // A reload with another button: uploaded, still without a reset.
  write_panel(panel(std::string(kBoard) + "      - { button: Btn2, pin: 23 }\n"));
  daemon->signal(SIGHUP);
  ASSERT_TRUE(wait_until([&] { return count_in_log("config uploaded") == 1; })) << log();
  EXPECT_EQ(board->numbers("stats"), (std::vector<double>{opens + 1, boots}));
  ASSERT_TRUE(wait_until([&] { return segment() == "  118.250"; })) << segment();
}

TEST_F(FirmwareTest, UnplugReplugAndAResetParkThenResume) {
  start_daemon(panel());
  ASSERT_TRUE(wait_until([&] { return online_times(1); })) << log();
  ASSERT_TRUE(wait_until([&] { return !lamp().empty() && lamp().back() == 0.0; }));
  ASSERT_TRUE(wait_until([&] { return segment() == "  118.250" && std::abs(duty() - 128.0 / 255.0) < 0.01; }));

  const auto before_unplug = mark();
  board->cmd("unplug");
  ASSERT_TRUE(wait_until([&] { return count_in_log("device mega offline", before_unplug) >= 1; })) << log();
  ASSERT_TRUE(wait_until([&] { return lamp().back() == -1.0; }));  // what the board fed parks
  board->cmd("replug");  // a new port behind the same by-id name; the board powers up
  ASSERT_TRUE(wait_until([&] { return online_times(2); })) << log();
  ASSERT_TRUE(wait_until([&] { return lamp().back() == 0.0; })) << log() << ::testing::PrintToString(lamp());  // its button read again
  ASSERT_TRUE(wait_until([&] { return segment() == "  118.250" && std::abs(duty() - 128.0 / 255.0) < 0.01; }))
      << segment() << " " << board->cmd("pwm");

  board->cmd("reset");  // its reset button, mid-run
  ASSERT_TRUE(wait_until([&] { return count_in_log("restarted") >= 1; })) << log();
  ASSERT_TRUE(wait_until([&] { return online_times(3); })) << log();
  ASSERT_TRUE(wait_until([&] { return segment() == "  118.250" && std::abs(duty() - 128.0 / 255.0) < 0.01; }))
      << segment() << " " << board->cmd("pwm");
  ASSERT_TRUE(wait_until([&] { return lcd() == "|COM1 118.250    |A,B;C/D 0.5     |"; })) << lcd();
  EXPECT_EQ(lamp().back(), 0.0);
  const auto l = lamp();
  EXPECT_GE(std::count(l.begin(), l.end(), -1.0), 2) << "parked while unplugged and while resetting";
}

// An invalid reload keeps the port (and the board) as they are. Then SIGKILL (nothing parks):
// the board keeps what it shows and drives. Started again: the port
// opens again, the board is asked who it is, its config is kept (it holds the same), its
// inputs are read again and every output is written again.
TEST_F(FirmwareTest, AfterASigkillTheBoardKeepsItsOutputsAndTheRestartHandshakesAgain) {
  start_daemon(panel());
  ASSERT_TRUE(wait_until([&] { return online_times(1); })) << log();
  ASSERT_TRUE(wait_until([&] { return segment() == "  118.250" && std::abs(duty() - 128.0 / 255.0) < 0.01; }))
      << segment() << " " << board->cmd("pwm");
  const auto opens = board->numbers("stats").at(0);
  // An invalid reload first: the running panel is kept, the port stays open (no reset).
  write_panel(panel(std::string(kBoard) + "      - { button: Btn2, pin: many }\n"));
  daemon->signal(SIGHUP);
  ASSERT_TRUE(wait_until([&] { return count_in_log("keeping the running panel") == 1; })) << log();
  EXPECT_EQ(board->numbers("stats").at(0), opens) << "the port was reopened on an invalid reload";
  EXPECT_EQ(segment(), "  118.250");
  daemon->signal(SIGKILL);
  EXPECT_EQ(daemon->wait(), 128 + SIGKILL);
  daemon.reset();
  std::this_thread::sleep_for(500ms);  // the test's subject: nothing changes after the kill
  EXPECT_EQ(segment(), "  118.250") << "the board keeps what it shows";
  EXPECT_NEAR(duty(), 128.0 / 255.0, 0.01) << "and what it drives";

  xp->set_value("test/com1", 121525);
  start_daemon(panel());
  ASSERT_TRUE(wait_until([&] { return online_times(1); })) << log();
  EXPECT_EQ(count_in_log("config uploaded"), 0) << log();
  EXPECT_EQ(count_in_log("config as it was"), 1) << log();
  EXPECT_EQ(board->numbers("stats").at(0), opens + 1);
  ASSERT_TRUE(wait_until([&] { return segment() == "  121.525"; })) << segment();
  ASSERT_TRUE(wait_until([&] { return lcd() == "|COM1 121.525    |A,B;C/D 0.5     |"; })) << lcd();
  ASSERT_TRUE(wait_until([&] { return !lamp().empty() && lamp().back() == 0.0; })) << log();  // its button read again
  EXPECT_NEAR(duty(), 128.0 / 255.0, 0.01);
}

TEST_F(FirmwareTest, GarbageAnOverlongLineAndABoardThatStopsAnswering) {
  start_daemon(panel());
  ASSERT_TRUE(wait_until([&] { return online_times(1); })) << log();
  const auto before_garbage = mark();
  board->cmd(R"(garbage \x01\xffjunk;\r\n7,Btn1;\r\n7,Btn1,5;\r\n99,zz;\r\n)");
  board->cmd("garbage 10," + std::string(3000, 'x') + ";\\r\\n");
  board->cmd("pin 22 0");
  ASSERT_TRUE(wait_until([&] { return dref("test/btn") == 1.0f; }));  // still read, still online
  EXPECT_EQ(count_in_log("device mega offline", before_garbage), 0) << log();
  board->cmd("pin 22 1");

  board->cmd("mute 1");  // the board stops answering (its keepalive too)
  ASSERT_TRUE(wait_until([&] { return count_in_log("stopped answering") >= 1; })) << log();
  // Reopened (a DTR reset each time), still silent: asked three times, then again later.
  const auto opens = board->numbers("stats").at(0);
  ASSERT_TRUE(wait_until([&] { return board->numbers("stats").at(0) >= opens + 2; }, 120s)) << log();
  EXPECT_EQ(count_in_log("device mega online"), 1) << log();
  board->cmd("mute 0");
  ASSERT_TRUE(wait_until([&] { return online_times(2); }, 120s)) << log();
  ASSERT_TRUE(wait_until([&] { return segment() == "  118.250"; })) << segment();
}

}  // namespace
}  // namespace pb::test
