// Runs INSIDE the test VM, in the same boot as the PCA9685 panel test (kernel.panel_run): the
// real `panelbridge run` binary with one panel on every kernel family, through each boundary of
// issue 13, judged by the output checker (tests/support/recording_check) on the --record file and
// on what the kernel devices received:
//   a uhid joystick (HID: two axes at rest, known only through GET_REPORT) feeds
//   a CAN frame on vcan0 with two signals (thr with park 0, rud without park),
//   a PCA9685 servo on i2c-stub, a Maestro Mini 12 target over a CDC-ACM gadget (ttyACM0),
//   a stepper on gpio-sim lines, and a GPIO lamp (a threshold without park).
// Boundaries: start (the joystick absent: park, or nothing, until it is measured), the joystick
// unplugged and back with new positions (park at the slew, then only values measured after),
// vcan0 down and up (CAN "peer restarted": the latest frame once), an invalid reload (kept, nothing
// moves, nothing reopened), reload (SIGHUP: nothing moves, no park flicker), SIGKILL then started again (the devices keep the killed run's values; the
// new run is a cold start judged on its own), stop (SIGTERM: slew to park, exit 0).
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <mutex>
#include <sstream>
#include <thread>

#include "../drivers/hid/real_descriptors.hpp"
#include "gpio_sim_chip.hpp"
#include "maestro_gadgets.hpp"
#include "support/recording_check.hpp"
#include "support/text_count.hpp"
#include "tests/kernel/i2c_stub.hpp"
#include "uhid_device.hpp"
#include "support/wait_until.hpp"

namespace pb {
namespace {

using test::count_of;

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;

// panelbridge sits next to this program's directory: build/tests/x -> build/bin/panelbridge.
std::string panelbridge_binary() { return (fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "bin/panelbridge").string(); }

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool eventually(const std::function<bool()>& pred, std::chrono::seconds limit = 30s) {
  return test::wait_until(pred, limit, 10ms);
}

// What a peer received, per value, with the time it came: one track per observed quantity.
struct Track {
  std::mutex m;
  std::vector<std::pair<Steady::time_point, double>> values;
  void add(Steady::time_point t, double v) {
    std::lock_guard lk(m);
    values.emplace_back(t, v);
  }
  std::vector<std::pair<Steady::time_point, double>> get() {
    std::lock_guard lk(m);
    return values;
  }
  std::vector<double> since(Steady::time_point from) {
    std::vector<double> out;
    for (const auto& [t, v] : get())
      if (t >= from) out.push_back(v);
    return out;
  }
  std::optional<double> last() {
    std::lock_guard lk(m);
    return values.empty() ? std::nullopt : std::optional<double>(values.back().second);
  }
  // As the checker takes them: seconds since `t0`, only the values that changed something.
  std::vector<recording::Write> writes(Steady::time_point t0) {
    std::vector<recording::Write> out;
    for (const auto& [t, v] : get()) {
      if (!out.empty() && out.back().value == v) continue;
      out.push_back({std::chrono::duration<double>(t - t0).count(), v});
    }
    return out;
  }
};

// The CAN side: a raw socket on vcan0 that keeps every frame 0x300 (thr, rud: 16 bits each).
class CanPeer {
 public:
  CanPeer() {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    ifreq ifr{};
    std::strcpy(ifr.ifr_name, "vcan0");
    ::ioctl(fd_, SIOCGIFINDEX, &ifr);
    sockaddr_can a{};
    a.can_family = AF_CAN;
    a.can_ifindex = ifr.ifr_ifindex;
    ok_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    thread_ = std::thread([this] { run(); });
  }
  ~CanPeer() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  bool ok() const { return ok_; }
  Track thr, rud;
  std::atomic<int> frames{0};

 private:
  void run() {
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) != 1) continue;
      can_frame f{};
      if (::read(fd_, &f, sizeof f) != sizeof f) {
        std::this_thread::sleep_for(20ms);  // the link is down: wait for it
        continue;
      }
      if ((f.can_id & CAN_SFF_MASK) != 0x300 || f.len != 8) continue;
      const auto t = Steady::now();
      thr.add(t, f.data[0] | (f.data[1] << 8));
      rud.add(t, f.data[2] | (f.data[3] << 8));
      ++frames;
    }
  }
  int fd_ = -1;
  bool ok_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The Maestro side of the ACM port: parses what the driver writes (Set Target 0x84, Set
// Multiple Targets 0x9F, speed and acceleration) into channel 1's targets, and answers Get
// Errors (0xA1) with none.
class MaestroPeer {
 public:
  explicit MaestroPeer(int fd) : fd_(fd), thread_([this] { run(); }) {}
  ~MaestroPeer() {
    stop_ = true;
    thread_.join();
  }
  Track target1;  // quarter-us
  std::atomic<int> multi{0};  // Set Multiple Targets seen

 private:
  void run() {
    std::vector<std::uint8_t> buf;
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) != 1) continue;
      std::uint8_t b[256];
      const ssize_t n = ::read(fd_, b, sizeof b);
      if (n <= 0) {
        std::this_thread::sleep_for(20ms);
        continue;
      }
      buf.insert(buf.end(), b, b + n);
      parse(buf);
    }
  }
  void parse(std::vector<std::uint8_t>& buf) {
    const auto t = Steady::now();
    for (;;) {
      if (buf.empty()) return;
      const std::uint8_t c = buf[0];
      std::size_t need = 1;
      if (c == 0x84 || c == 0x87 || c == 0x89) need = 4;
      else if (c == 0x90) need = 2;
      else if (c == 0x9F) need = buf.size() >= 2 ? 3 + 2 * std::size_t(buf[1]) : 2;
      if (buf.size() < need) return;
      if (c == 0x84 && buf[1] == 1) target1.add(t, buf[2] | (buf[3] << 7));
      if (c == 0x9F) {
        ++multi;
        for (std::size_t i = 0; i < buf[1]; ++i)
          if (buf[2] + i == 1) target1.add(t, buf[3 + 2 * i] | (buf[4 + 2 * i] << 7));
      }
      if (c == 0xA1) {
        const std::uint8_t none[2] = {0, 0};
        [[maybe_unused]] auto w = ::write(fd_, none, 2);
      }
      if (c == 0x90) {
        const std::uint8_t pos[2] = {0, 0};
        [[maybe_unused]] auto w = ::write(fd_, pos, 2);
      }
      buf.erase(buf.begin(), buf.begin() + std::ptrdiff_t(need));
    }
  }
  int fd_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

int open_raw(const char* path) {
  const int fd = ::open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return -1;
  termios t{};
  ::tcgetattr(fd, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(fd, TCSANOW, &t);
  return fd;
}

// The joystick's report: X and Y (bytes 6..9, 16 bits, 0..65535) at rest, nothing else.
std::vector<std::uint8_t> stick(std::uint16_t x, std::uint16_t y) {
  std::vector<std::uint8_t> r(28, 0);
  r[0] = 0x03;
  r[5] = 0x88;  // both hats released
  r[6] = std::uint8_t(x), r[7] = std::uint8_t(x >> 8);
  r[8] = std::uint8_t(y), r[9] = std::uint8_t(y >> 8);
  return r;
}

// thr = X x 100, rud = Y x 100. On the devices: CAN raw thr x 10 (park 0) and rud x 10 (no
// park); servo.0 and the Maestro's servo.1 1000 + 10 x thr us at 200 thr/s (2000 us/s), park
// 0 (the Maestro's servo.2 the same from rud: channels 1 and 2 of one change set are one Set
// Multiple Targets); the stepper 0.3 degree per thr; the lamp lit at thr >= 50 (no park: it
// holds).
std::string panel(const std::string& bus) {
  return "panel: vm-boundaries\n"
         "devices:\n"
         "  stick: { driver: hid, match: { vid: 0x2341, pid: 0x8036, serial: PB-VMB }, reconnect: { first_ms: 50, max_ms: 200 } }\n"
         "  bus:\n"
         "    driver: can\n"
         "    interface: vcan0\n"
         "    reconnect: { first_ms: 20, max_ms: 100 }\n"
         "    signals:\n"
         "      - { name: thr, id: 0x300, start_bit: 0, length: 16, direction: output }\n"
         "      - { name: rud, id: 0x300, start_bit: 16, length: 16, direction: output }\n"
         "  servos: { driver: pca9685, bus: " + bus + ", address: 0x40, outputs: [servo.0] }\n"
         "  trim: { driver: maestro, port: /dev/ttyACM0, model: mini12, poll: 60s, reconnect: { first_ms: 100, max_ms: 400 } }\n"
         "  needles: { driver: stepper, chip: pb-vm-steps, motors: { vsi: { step: 0, dir: 1, preset: x27.168, range: 30, home: never } } }\n"
         "  lamps: { driver: gpio, chip: pb-vm-lamps, outputs: { lamp: { line: 2 } } }\n"
         "  rec: { driver: sim, outputs: [servo, rud, lamp] }\n"
         "inputs:\n"
         "  - { from: stick/axis.X, to: sim/thr, calibrate: [[0, 0], [1, 100]] }\n"
         "  - { from: stick/axis.Y, to: sim/rud, calibrate: [[0, 0], [1, 100]] }\n"
         "outputs:\n"
         "  - { from: sim/thr, to: bus/thr, calibrate: [[0, 0], [100, 1000]], park: 0 }\n"
         "  - { from: sim/rud, to: bus/rud, calibrate: [[0, 0], [100, 1000]] }\n"
         "  - { from: sim/thr, to: servos/servo.0, calibrate: [[0, 1000], [100, 2000]], slew: 200, park: 0 }\n"
         "  - { from: sim/thr, to: trim/servo.1, calibrate: [[0, 1000], [100, 2000]], slew: 200, park: 0 }\n"
         "  - { from: sim/rud, to: trim/servo.2, calibrate: [[0, 1000], [100, 2000]], slew: 200, park: 0 }\n"
         "  - { from: sim/thr, to: needles/vsi, calibrate: [[0, 0], [100, 30]], slew: 200, park: 0 }\n"
         "  - { from: sim/thr, to: lamps/lamp, threshold: 50 }\n"
         // The same shapes on a sim device: the --record file has their writes for the checker.
         "  - { from: sim/thr, to: rec/servo, calibrate: [[0, 1000], [100, 2000]], slew: 200, park: 0 }\n"
         "  - { from: sim/rud, to: rec/rud, calibrate: [[0, 0], [100, 1000]] }\n"
         "  - { from: sim/thr, to: rec/lamp, threshold: 50 }\n";
}

int counts(double us) { return static_cast<int>(std::lround(us / 19988.48 * 4096)); }

class Daemon {
 public:
  Daemon(const std::string& config, const std::string& record, const std::string& log) : log_(log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      std::freopen(log.c_str(), "w", stdout);
      ::dup2(::fileno(stdout), 2);
      const std::string bin = panelbridge_binary();
      ::execl(bin.c_str(), bin.c_str(), "run", "--config", config.c_str(), "--record", record.c_str(),
              static_cast<char*>(nullptr));
      std::_Exit(127);
    }
  }
  ~Daemon() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  void signal(int s) { ::kill(pid_, s); }
  std::string log() const { return read_file(log_); }
  bool wait_log(const std::string& text, std::size_t n = 1) {
    return eventually([&] { return count_of(log(), text) >= n; });
  }
  int wait() {
    int st = 0;
    const auto end = Steady::now() + 30s;
    while (Steady::now() < end) {
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      std::this_thread::sleep_for(20ms);
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  std::string log_;
};

// The PCA9685's servo.0 OFF count, sampled while the test runs (i2c-stub keeps the registers).
class PcaSampler {
 public:
  explicit PcaSampler(const std::string& bus) : peek_(bus, 0x40), thread_([this] { run(); }) {}
  ~PcaSampler() {
    stop_ = true;
    thread_.join();
  }
  Track off0;
  int now() const { return peek_.pca9685_off(0); }

 private:
  void run() {
    int last = -2;
    while (!stop_) {
      const int v = peek_.pca9685_off(0);
      if (v != last && v >= 0) off0.add(Steady::now(), v);
      last = v;
      std::this_thread::sleep_for(2ms);
    }
  }
  vmtest::I2cPeek peek_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(PanelBoundariesInKernel, EveryFamilyAtStartUnplugPeerRestartReloadSigkillRestartAndStop) {
  // The kernel's devices: gpio-sim chips, vcan0, the i2c-stub bus, the ACM gadget.
  test::require_gpio_sim();
  test::GpioSimChip lamps("pbvmlamps", "pb-vm-lamps", 4), steps("pbvmsteps", "pb-vm-steps", 4);
  std::system("ip link add dev vcan0 type vcan 2>/dev/null");
  ASSERT_EQ(std::system("ip link set vcan0 up"), 0);
  const std::string bus = vmtest::find_i2c_stub_bus();
  ASSERT_FALSE(bus.empty()) << "no i2c-stub adapter";
  pb::testing::AcmGadget gadget(0x1ffb, 0x008a, "00099999");
  ASSERT_TRUE(pb::testing::wait_for_path("/dev/ttyACM0", 100));
  ASSERT_TRUE(pb::testing::wait_for_path("/dev/ttyGS0", 100));
  const int gs = open_raw("/dev/ttyGS0");
  ASSERT_GE(gs, 0);
  CanPeer can;
  ASSERT_TRUE(can.ok());
  MaestroPeer maestro(gs);
  PcaSampler pca(bus);

  const auto dir = fs::current_path();
  // The recording goes to the guest's tmpfs, not the run directory (the host's share over 9p):
  // a slow write there would hold the loop between a value's computation and its time stamp,
  // and the checker would see a slew step that never happened.
  const std::string cfg = (dir / "vm-boundaries.yaml").string(), rec = "/tmp/vm-boundaries.jsonl";
  std::ofstream(cfg) << panel(bus);
  const auto t0 = Steady::now();
  Daemon d(cfg, rec, (dir / "vm-boundaries.log").string());

  // Start, joystick absent: everything that has a park value rests there; the CAN frame waits
  // for rud (no park), the lamp (no park) is not driven.
  ASSERT_TRUE(d.wait_log("device servos online")) << d.log();
  ASSERT_TRUE(d.wait_log("device trim online")) << d.log();
  ASSERT_TRUE(eventually([&] { return maestro.target1.last() == 4000.0; })) << d.log();  // 1000 us
  ASSERT_TRUE(eventually([&] { return pca.now() == counts(1000); })) << d.log();
  std::this_thread::sleep_for(500ms);  // the test's subject: no frame in that time
  EXPECT_EQ(can.frames.load(), 0) << "a frame went out with rud never measured";
  EXPECT_EQ(lamps.value(2), 0);

  // The joystick appears with its levers at rest (thr 60, rud 25), sending no report: only
  // GET_REPORT at open tells the daemon where they are.
  const auto plugged = Steady::now();
  auto joy = std::make_unique<pb::testing::UhidDevice>(hid::testdata::arduino_joystick_library, 0x2341, 0x8036,
                                                       "Arduino Leonardo", "PB-VMB");
  joy->set_state(stick(39321, 16384));
  // Both signals of the frame: the peer adds thr, then rud (the test may look in between).
  ASSERT_TRUE(eventually([&] { return can.thr.last() == 600.0 && can.rud.last().has_value(); })) << d.log();
  EXPECT_EQ(can.rud.get().front().second, 250.0) << "the first frame is complete";
  EXPECT_EQ(can.thr.get().front().second, 600.0);
  ASSERT_TRUE(eventually([&] { return pca.now() == counts(1600); })) << d.log();
  ASSERT_TRUE(eventually([&] { return maestro.target1.last() == 6400.0; })) << d.log();
  ASSERT_TRUE(eventually([&] { return lamps.value(2) == 1; }));
  EXPECT_GE(joy->get_reports(), 1);
  EXPECT_GT(maestro.multi.load(), 0) << "a Mini Maestro gets a change set as Set Multiple Targets";

  // Unplugged: the outputs park (CAN thr at once, the servos at their slew); the lamp and rud
  // hold. Back with the levers elsewhere (thr 80, rud 50): only those values are shown.
  const auto unplugged = Steady::now();
  joy.reset();
  ASSERT_TRUE(d.wait_log("device stick offline", 2)) << d.log();  // the first: absent at start
  ASSERT_TRUE(eventually([&] { return pca.now() == counts(1000); })) << d.log();
  ASSERT_TRUE(eventually([&] { return maestro.target1.last() == 4000.0; }));
  ASSERT_TRUE(eventually([&] { return can.thr.last() == 0.0; }));
  EXPECT_EQ(lamps.value(2), 1);
  const auto replugged = Steady::now();
  joy = std::make_unique<pb::testing::UhidDevice>(hid::testdata::arduino_joystick_library, 0x2341, 0x8036,
                                                  "Arduino Leonardo", "PB-VMB");
  joy->set_state(stick(52428, 32768));
  ASSERT_TRUE(eventually([&] { return can.thr.last() == 800.0 && can.rud.last() == 500.0; })) << d.log();
  ASSERT_TRUE(eventually([&] { return pca.now() == counts(1800); })) << d.log();
  ASSERT_TRUE(eventually([&] { return maestro.target1.last() == 7200.0; }));
  for (double v : can.thr.since(unplugged)) EXPECT_TRUE(v == 0.0 || v == 800.0) << "thr " << v << " after the unplug";
  for (double v : pca.off0.since(replugged)) EXPECT_LE(v, counts(1800)) << "servo.0 past the new value";

  // vcan0 down and up (the CAN peer restarted): the latest frame, once.
  const int before_down = can.frames.load();
  ASSERT_EQ(std::system("ip link set vcan0 down"), 0);
  ASSERT_TRUE(d.wait_log("device bus offline", 1)) << d.log();
  ASSERT_EQ(std::system("ip link set vcan0 up"), 0);
  ASSERT_TRUE(d.wait_log("device bus online", 2)) << d.log();
  ASSERT_TRUE(eventually([&] { return can.frames.load() > before_down; }));
  std::this_thread::sleep_for(300ms);  // the test's subject: no second frame follows
  EXPECT_EQ(can.frames.load(), before_down + 1) << "one frame after the link came back";
  EXPECT_EQ(can.thr.last(), 800.0);
  EXPECT_EQ(can.rud.last(), 500.0);

  // An invalid reload (one bad value in the CAN device): the running panel is kept, every device
  // left as it is (no reopen, nothing moves), the error named at FILE:LINE:COL.
  {
    std::string broken = panel(bus);
    const std::string good = "reconnect: { first_ms: 20, max_ms: 100 }";
    const auto at = broken.find(good);
    broken.replace(at, good.size(), "reconnect_ms: [20, fast]");
    const auto line = 1 + std::count(broken.begin(), broken.begin() + std::ptrdiff_t(at), '\n');
    std::ofstream(cfg) << broken;
    const auto trim_online = count_of(d.log(), "device trim online"), offline = count_of(d.log(), "offline");
    const auto bad_hup = Steady::now();
    d.signal(SIGHUP);
    ASSERT_TRUE(d.wait_log("keeping the running panel")) << d.log();
    std::this_thread::sleep_for(1000ms);  // the test's subject: nothing reopens or moves in that time
    EXPECT_NE(d.log().find(cfg + ":" + std::to_string(line) + ":"), std::string::npos) << d.log();
    EXPECT_EQ(count_of(d.log(), "device trim online"), trim_online) << "a device reopened on an invalid reload";
    EXPECT_EQ(count_of(d.log(), "offline"), offline) << "a device went offline on an invalid reload";
    for (double v : pca.off0.since(bad_hup)) EXPECT_EQ(v, counts(1800)) << "servo.0 moved on an invalid reload";
    for (double v : maestro.target1.since(bad_hup)) EXPECT_EQ(v, 7200.0) << "the Maestro moved on an invalid reload";
    for (double v : can.thr.since(bad_hup)) EXPECT_EQ(v, 800.0) << "thr moved on an invalid reload";
    EXPECT_EQ(lamps.value(2), 1);
  }

  // Reload: the same panel read again; nothing moves, nothing flickers to park.
  std::ofstream(cfg) << panel(bus);
  const auto hup = Steady::now();
  d.signal(SIGHUP);
  ASSERT_TRUE(d.wait_log("reloaded")) << d.log();
  ASSERT_TRUE(d.wait_log("device trim online", 2)) << d.log();
  std::this_thread::sleep_for(1500ms);  // the test's subject: nothing moves until past the reload's grace
  for (double v : pca.off0.since(hup)) EXPECT_EQ(v, counts(1800)) << "servo.0 moved during the reload";
  for (double v : maestro.target1.since(hup)) EXPECT_EQ(v, 7200.0) << "the Maestro moved during the reload";
  for (double v : can.thr.since(hup)) EXPECT_EQ(v, 800.0) << "thr moved during the reload";
  EXPECT_EQ(lamps.value(2), 1);

  // SIGKILL (a crash, the OOM killer): nothing parks. The devices keep what they had (the
  // PCA9685 pulses on, the Maestro holds its target); no frame leaves a dead daemon.
  const auto killed = Steady::now();
  d.signal(SIGKILL);
  ASSERT_EQ(d.wait(), 128 + SIGKILL);
  const int frames_at_kill = can.frames.load();
  std::this_thread::sleep_for(500ms);  // the test's subject: nothing happens after the kill
  EXPECT_EQ(pca.now(), counts(1800)) << "the PCA9685 keeps the killed run's pulse";
  EXPECT_EQ(maestro.target1.last(), 7200.0) << "the Maestro keeps its target";
  EXPECT_EQ(can.frames.load(), frames_at_kill) << "a frame after the kill";
  std::cout << "lamp line after the kill: " << lamps.value(2) << " (gpio-sim restores a released line's pull)\n";

  // Started again (systemd's Restart=): a cold start of its own. The joystick is measured
  // again at open (GET_REPORT); until then everything with a park value rests there and the
  // rest waits; then the values measured now (thr 80, rud 50), the servos at their slew.
  const auto restarted = Steady::now();
  const std::string rec2 = "/tmp/vm-boundaries-2.jsonl";
  Daemon d2(cfg, rec2, (dir / "vm-boundaries-2.log").string());
  ASSERT_TRUE(d2.wait_log("device stick online")) << d2.log();
  ASSERT_TRUE(eventually([&] { return can.thr.last() == 800.0 && can.rud.last() == 500.0; })) << d2.log();
  ASSERT_TRUE(eventually([&] { return pca.now() == counts(1800); })) << d2.log();
  ASSERT_TRUE(eventually([&] { return maestro.target1.last() == 7200.0; })) << d2.log();
  ASSERT_TRUE(eventually([&] { return lamps.value(2) == 1; })) << d2.log();
  std::this_thread::sleep_for(500ms);  // the test's subject: nothing but these values in that time
  for (double v : can.thr.since(restarted)) EXPECT_TRUE(v == 0.0 || v == 800.0) << "thr " << v << " after the restart";
  for (double v : can.rud.since(restarted)) EXPECT_EQ(v, 500.0) << "rud has no park: nothing until it is measured";
  for (double v : pca.off0.since(restarted)) EXPECT_LE(v, counts(1800)) << "servo.0 past the measured value";

  // Stop: everything with a park value slews there; the daemon exits 0.
  const auto term = Steady::now();
  d2.signal(SIGTERM);
  ASSERT_EQ(d2.wait(), 0) << d2.log();
  std::cout << "panelbridge log (killed run):\n" << d.log() << "panelbridge log (restarted run):\n" << d2.log();
  EXPECT_EQ(pca.now(), counts(1000));
  EXPECT_EQ(maestro.target1.last(), 4000.0);
  EXPECT_EQ(can.thr.last(), 0.0);
  EXPECT_EQ(can.rud.last(), 500.0);  // no park: it keeps its last value
  EXPECT_EQ(steps.value(1), 0) << "the stepper's last move was toward 0";
  EXPECT_EQ(count_of(d.log() + d2.log(), "GET_REPORT"), 0u) << "the uhid joystick answers GET_REPORT";

  // The checker, on each run's recording and on what the devices received from each run (a
  // cold start knows nothing of where the killed run left a device: each run is judged alone).
  // The recording's stamps are read by the sim device when it takes each write; a TCG guest on
  // a busy host is preempted mid-turn, so two stamps can be closer than their turns by tens
  // of ms: 20 ms of slack (40 us of a 2000 us/s slew, against a jump to park of hundreds).
  EXPECT_EQ(recording::describe(recording::check_recording_file(rec, 0.02)), "");
  EXPECT_EQ(recording::describe(recording::check_recording_file(rec2, 0.02)), "");
  auto s = [&](Steady::time_point t) { return std::chrono::duration<double>(t - t0).count(); };
  auto in = [&](Track& track, Steady::time_point from, Steady::time_point to) {
    std::vector<recording::Write> out;
    for (const auto& w : track.writes(t0))
      if (w.t >= s(from) && w.t < s(to)) out.push_back(w);
    return out;
  };
  // The restarted run: park (or nothing) until the first value it measured reached the device.
  auto measured_again = [&](Track& track, double park) {
    for (const auto& w : in(track, restarted, term))
      if (w.value != park) return w.t;
    return s(term);
  };
  const auto end = Steady::time_point::max();
  const std::vector<recording::Span> run1 = {{0, s(plugged)}, {s(unplugged), s(replugged)}};
  struct Judged {
    const char* name;
    Track& track;
    recording::OutputRule rule;
    double park;
  };
  // What the devices received is timed by its receiver, and under emulation (TCG, a USB gadget,
  // a sampler thread) writes the daemon made 4 ms apart arrive bunched: the slew is judged with
  // 100 ms worth of slack (41 counts, 800 quarter-us), far below the jump to park it is there
  // to catch (123 counts, 2400). The recording's copy of the same output (rec/servo) is judged
  // more closely, by the times the daemon's sim device read (above).
  Judged judged[] = {
      {"bus/thr", can.thr, {0.0, std::nullopt, false, 1e-6, 0.3}, 0.0},
      {"bus/rud", can.rud, {std::nullopt, std::nullopt, false, 1e-6, 0.3}, -1.0},
      {"servos/servo.0", pca.off0, {double(counts(1000)), 410.0, false, 41.0, 0.3}, double(counts(1000))},
      {"trim/servo.1", maestro.target1, {4000.0, 8000.0, false, 800.0, 0.3}, 4000.0},
  };
  for (auto& j : judged) {
    EXPECT_EQ(recording::describe(recording::check_writes(std::string(j.name) + " (killed run)",
                                                          in(j.track, t0, killed), run1, j.rule)),
              "");
    const std::vector<recording::Span> run2 = {{s(restarted), measured_again(j.track, j.park)}, {s(term), 1e9}};
    EXPECT_EQ(recording::describe(recording::check_writes(std::string(j.name) + " (restarted run)",
                                                          in(j.track, restarted, end), run2, j.rule)),
              "");
  }
  ::close(gs);
}

}  // namespace
}  // namespace pb
