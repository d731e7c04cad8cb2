// Runs INSIDE the test VM (tests/kernel/runvm.sh), against the real kernel: virtual devices
// made with /dev/uhid appear as /dev/hidrawN, and the HID driver finds them by match, reads
// them through the contract, writes output reports to them, and follows unplug and replug.
#include <boost/asio/io_context.hpp>
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <thread>
#include <variant>

#include "../drivers/hid/listed_names.hpp"
#include "../drivers/hid/real_descriptors.hpp"
#include "drivers/hid/channel_listing.hpp"
#include "drivers/hid/report_descriptor.hpp"
#include "drivers/hid/hid_driver.hpp"
#include "drivers/hid/hid_enumeration.hpp"
#include "uhid_device.hpp"
#include "support/run_loop.hpp"
#include "support/driver_events.hpp"

namespace pb::hid {
namespace {

using namespace std::chrono_literals;
using drivers::ChannelId;
using drivers::DeviceState;
using pb::testing::UhidDevice;

// Leonardo-style ids for the ArduinoJoystickLibrary board; the serials are per test.
constexpr std::uint16_t leonardo_vid = 0x2341, leonardo_pid = 0x8036;

struct Recorder : drivers::DriverEvents {
  struct Sample {
    ChannelId channel;
    double value;
  };
  std::vector<Sample> samples;
  std::vector<std::pair<DeviceState, std::string>> states;
  std::vector<std::string> faults;
  std::vector<std::size_t> batches;  // the size of each on_samples() delivery
  void on_sample(ChannelId c, double v, drivers::Clock::time_point) override { samples.push_back({c, v}); }
  void on_samples(std::span<const drivers::Sample> batch, drivers::Clock::time_point t) override {
    batches.push_back(batch.size());
    DriverEvents::on_samples(batch, t);
  }
  void on_state(DeviceState s, std::string_view why) override { states.emplace_back(s, std::string(why)); }
  void on_fault(std::string_view text) override { faults.emplace_back(text); }
  std::optional<double> last(ChannelId c) const {
    for (auto it = samples.rbegin(); it != samples.rend(); ++it)
      if (it->channel == c) return it->value;
    return std::nullopt;
  }
  std::size_t count(ChannelId c) const {
    std::size_t n = 0;
    for (const auto& s : samples) n += s.channel == c;
    return n;
  }
};

// Runs the loop until `done` holds; the limit only keeps a broken kernel from hanging the test.
bool run_until(boost::asio::io_context& loop, const std::function<bool()>& done, std::chrono::seconds limit = 20s) {
  return test::run_loop_until(loop, done, limit, 20ms);
}

ChannelId id(const drivers::BindResult& r) { return pb::test::bound_channel(r); }

// uhid creates the hidraw node asynchronously: wait until enumeration sees it.
bool wait_for_serial(const std::string& serial) {
  for (int i = 0; i < 200; ++i) {
    for (const auto& d : enumerate_hid())
      if (d.serial == serial) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

HidSettings leonardo(const std::string& serial) {
  HidSettings s;
  s.match.vid = leonardo_vid;
  s.match.pid = leonardo_pid;
  s.match.serial = serial;
  s.reconnect.first = 50ms;
  s.reconnect.max = 200ms;
  return s;
}

std::vector<std::uint8_t> joystick_report(std::uint8_t buttons0, std::uint8_t hats, std::uint16_t x, std::uint16_t rz) {
  std::vector<std::uint8_t> r(28, 0);
  r[0] = 0x03;
  r[1] = buttons0;
  r[5] = hats;
  r[6] = std::uint8_t(x), r[7] = std::uint8_t(x >> 8);
  r[16] = std::uint8_t(rz), r[17] = std::uint8_t(rz >> 8);
  return r;
}

TEST(HidDriverInKernel, FindsJoystickByIdsAndReadsAxesButtonsHat) {
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-READ");
  boost::asio::io_context loop;
  Recorder rec;
  HidDriver drv("stick", leonardo("PB-READ"));
  auto x = id(drv.bind_input("axis.X"));
  auto b1 = id(drv.bind_input("button.1"));
  auto b2 = id(drv.bind_input("button.2"));
  auto hat = id(drv.bind_input("hat.1"));
  auto rz = id(drv.bind_input("axis.RZ.raw"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; })) << "never online";
  EXPECT_EQ(drv.path().rfind("/dev/hidraw", 0), 0u) << drv.path();
  dev.input(joystick_report(0x01, 0x86, 0xffff, 1234));  // button 1, hat 1 = 6 (west)
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(rz).has_value(); }));
  EXPECT_EQ(rec.last(x), 1.0);
  EXPECT_EQ(rec.last(b1), 1.0);
  EXPECT_EQ(rec.last(b2), 0.0);
  EXPECT_EQ(rec.last(hat), 270.0);
  EXPECT_EQ(rec.last(rz), 1234.0);
  // Only changes are delivered after the first report.
  dev.input(joystick_report(0x00, 0x88, 0xffff, 1234));
  ASSERT_TRUE(run_until(loop, [&] { return rec.count(b1) == 2; }));
  run_until(loop, [&] { return rec.count(hat) == 2; });
  EXPECT_EQ(rec.last(b1), 0.0);
  EXPECT_EQ(rec.last(hat), -1.0);  // released
  EXPECT_EQ(rec.count(x), 1u);
  EXPECT_EQ(drv.counters().samples_in, 2u);
  // One report is one batch: every sample came in one, the last report's 2 changes together.
  std::size_t batched = 0;
  for (auto n : rec.batches) batched += n;
  EXPECT_EQ(batched, rec.samples.size());
  ASSERT_FALSE(rec.batches.empty());
  EXPECT_EQ(rec.batches.back(), 2u);
  drv.stop();
}

TEST(HidDriverInKernel, SerialPicksOneOfTwoIdenticalBoards) {
  UhidDevice a(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-A");
  UhidDevice b(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-B");
  boost::asio::io_context loop;
  Recorder rec;
  HidDriver drv("right", leonardo("PB-B"));
  auto x = id(drv.bind_input("axis.X.raw"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; }));
  a.input(joystick_report(0, 0x88, 111, 0));
  b.input(joystick_report(0, 0x88, 222, 0));
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(x).has_value(); }));
  loop.restart();
  loop.run_for(200ms);  // give a wrongly matched board's report a chance to show up
  EXPECT_EQ(rec.last(x), 222.0);
  EXPECT_EQ(rec.count(x), 1u);
  drv.stop();
}

// The Asus gamepad (its LEDs are an output report: led.2 and led.4 are bits 1 and 3 of report
// 2) and a driver bound to two of them, started.
struct LedPad {
  UhidDevice dev{testdata::asus_gamepad, 0x0b05, 0x4500, "Asus gamepad", "PB-LED"};
  boost::asio::io_context loop;
  Recorder rec;
  HidDriver drv{"pad", settings()};
  ChannelId led2 = id(drv.bind_output("led.2"));
  ChannelId led4 = id(drv.bind_output("led.4"));
  static HidSettings settings() {
    HidSettings s;
    s.match.vid = 0x0b05;
    s.match.serial = "PB-LED";
    return s;
  }
  bool started() {
    drv.start(loop, rec);
    return run_until(loop, [&] { return drv.state() == DeviceState::online; });
  }
};

TEST(HidDriverInKernel, OutputReportReachesTheDevice) {
  LedPad pad;
  auto& [dev, loop, rec, drv, led2, led4] = pad;
  ASSERT_TRUE(pad.started());
  drv.write(led2, 1.0);
  drv.write(led4, 1.0);  // coalesced with led.2 into one report
  drv.flush();
  loop.restart();
  loop.run_for(50ms);
  auto out = dev.wait_output(5s);
  ASSERT_TRUE(out);
  EXPECT_EQ(*out, (std::vector<std::uint8_t>{0x02, 0x0a}));
  EXPECT_EQ(drv.counters().writes_out, 1u);
  drv.stop();
}

// SIGTERM's device half: the runtime writes each LED's park value and stops the drivers (the
// generic part, RunE2E.SigtermParksEveryOutputAndExitsZero); stop() sends what was written last
// even though no flush followed it, in one report, before the hidraw node is closed.
TEST(HidDriverInKernel, StopSendsTheParkValuesWrittenLastInOneReport) {
  LedPad pad;
  auto& [dev, loop, rec, drv, led2, led4] = pad;
  ASSERT_TRUE(pad.started());
  drv.write(led2, 1.0);
  drv.write(led4, 1.0);
  drv.flush();
  loop.restart();
  loop.run_for(50ms);
  auto lit = dev.wait_output(5s);
  ASSERT_TRUE(lit);
  EXPECT_EQ(*lit, (std::vector<std::uint8_t>{0x02, 0x0a}));
  drv.write(led2, 0.0);  // the park values, as the runtime writes them at stop
  drv.write(led4, 0.0);
  drv.stop();
  auto parked = dev.wait_output(5s);
  ASSERT_TRUE(parked) << "the park values never reached the device";
  EXPECT_EQ(*parked, (std::vector<std::uint8_t>{0x02, 0x00}));
  EXPECT_FALSE(dev.wait_output(200ms)) << "more than one report at stop";
}

TEST(HidDriverInKernel, UnplugGoesOfflineReplugComesBackAndReReadsState) {
  UhidDevice dev(testdata::asus_gamepad, 0x0b05, 0x4501, "Asus gamepad", "PB-PLUG");
  boost::asio::io_context loop;
  Recorder rec;
  HidSettings s;
  s.match.vid = 0x0b05;
  s.match.pid = 0x4501;
  // Retries a minute apart: coming back within the test's limit needs the udev monitor.
  s.reconnect.first = 60s;
  s.reconnect.max = 60s;
  HidDriver drv("pad", s);
  auto x = id(drv.bind_input("axis.X.raw"));
  auto led1 = id(drv.bind_output("led.1"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; }));
  std::vector<std::uint8_t> rep = {0x01, 0, 0, 42, 0, 0, 0, 0, 0};
  dev.input(rep);
  ASSERT_TRUE(run_until(loop, [&] { return rec.count(x) == 1; }));

  dev.destroy();
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::offline; })) << "no offline after unplug";
  EXPECT_EQ(rec.states.back().first, DeviceState::offline);
  drv.write(led1, 0.0);  // kept while unplugged: only the latest is sent on replug
  drv.flush();
  drv.write(led1, 1.0);
  drv.flush();

  dev.create();
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; })) << "no online after replug";
  EXPECT_EQ(drv.counters().reconnects, 1u);
  auto out = dev.wait_output(5s);
  ASSERT_TRUE(out);
  EXPECT_EQ(*out, (std::vector<std::uint8_t>{0x02, 0x01}));
  EXPECT_FALSE(dev.wait_output(200ms)) << "an older LED state followed the latest";
  dev.input(rep);  // same value as before the unplug: delivered again after a reconnect
  ASSERT_TRUE(run_until(loop, [&] { return rec.count(x) == 2; }));
  EXPECT_EQ(rec.last(x), 42.0);
  drv.stop();
}

// A USB joystick with idle rate 0 sends nothing until moved: the driver asks each input
// report once at open (GET_REPORT, HIDIOCGINPUT), so a lever at rest is measured at start.
TEST(HidDriverInKernel, GetReportAtOpenDeliversALeverAtRest) {
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-REST");
  dev.set_state(joystick_report(0x02, 0x88, 700, 0));  // never sent: the device is at rest
  boost::asio::io_context loop;
  Recorder rec;
  HidDriver drv("stick", leonardo("PB-REST"));
  auto x = id(drv.bind_input("axis.X.raw"));
  auto b2 = id(drv.bind_input("button.2"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(x).has_value(); })) << "the lever at rest was never measured";
  EXPECT_EQ(rec.last(x), 700.0);
  EXPECT_EQ(rec.last(b2), 1.0);
  EXPECT_GE(dev.get_reports(), 1);
  EXPECT_TRUE(rec.faults.empty()) << rec.faults.front();
  // Unplugged and back: asked again, and delivered again though nothing changed.
  dev.destroy();
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::offline; }));
  dev.create();
  dev.set_state(joystick_report(0x02, 0x88, 700, 0));
  ASSERT_TRUE(run_until(loop, [&] { return rec.count(x) == 2; }));
  EXPECT_EQ(rec.last(x), 700.0);
  drv.stop();
}

// A storm of reports while the loop does not read: hidraw keeps 63 and drops the newer ones,
// so the reports read end where the 63rd left the lever. The driver reads every kept report,
// then asks the device where it is now (GET_REPORT): the lever reads 200, its last position,
// not 63.
TEST(HidDriverInKernel, AReportStormPastHidrawsBufferEndsOnTheDevicesState) {
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-STORM");
  dev.set_state(joystick_report(0, 0x88, 0, 0));  // at rest at 0 when opened
  boost::asio::io_context loop;
  Recorder rec;
  HidDriver drv("stick", leonardo("PB-STORM"));
  auto x = id(drv.bind_input("axis.X.raw"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online && rec.last(x).has_value(); }));
  const int asked = dev.get_reports();
  for (std::uint16_t k = 1; k <= 200; ++k) dev.input(joystick_report(0, 0x88, k, 0));
  // The test's subject: the loop does not read for a while; the kernel has taken every report
  // (and dropped the newer).
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(x) == 200.0; })) << "the lever read " << rec.last(x).value_or(-1);
  EXPECT_GT(dev.get_reports(), asked) << "asked where the device is now";
  EXPECT_LE(rec.count(x), 66u) << "63 kept reports, the open's and the one asked";
  // A few reports at a time are only read (no GET_REPORT for each).
  const int after = dev.get_reports();
  dev.input(joystick_report(0, 0x88, 300, 0));
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(x) == 300.0; }));
  EXPECT_EQ(dev.get_reports(), after);
  drv.stop();
}

// read_every_ms: a lever streaming a report every 2 ms, read every 50 ms. The reports that came
// meanwhile wait in hidraw and are drained in one wake-up, each still its own batch, in order,
// none lost; then a button pressed after a quiet spell is read in a read of its own.
TEST(HidDriverInKernel, ReadEveryDrainsAStreamOncePerIntervalEachReportItsOwnBatch) {
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-PACED");
  dev.set_state(joystick_report(0, 0x88, 0, 0));
  boost::asio::io_context loop;
  Recorder rec;
  auto settings = leonardo("PB-PACED");
  settings.read_every = 50ms;
  HidDriver drv("quadrant", settings);
  auto x = id(drv.bind_input("axis.X.raw"));
  auto b1 = id(drv.bind_input("button.1"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online && rec.last(x).has_value(); }));
  const auto reads_before = drv.counters().reads;
  const std::size_t batches_before = rec.batches.size();
  constexpr std::uint16_t kReports = 150;
  const auto began = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point ended;
  std::thread lever([&] {
    for (std::uint16_t k = 1; k <= kReports; ++k) {
      dev.input(joystick_report(0, 0x88, k, 0));
      std::this_thread::sleep_for(2ms);
    }
    ended = std::chrono::steady_clock::now();
  });
  const bool all = run_until(loop, [&] { return rec.last(x) == double(kReports); });
  lever.join();
  ASSERT_TRUE(all) << "the lever read " << rec.last(x).value_or(-1);
  // Every report, in order, one batch each (a stall of the VM past 63 reports would drop the
  // oldest as hidraw does; 2 ms apart that needs a 126 ms stall between two 50 ms reads).
  std::vector<double> seen;
  for (const auto& smp : rec.samples)
    if (smp.channel == x && smp.value > 0) seen.push_back(smp.value);
  ASSERT_EQ(seen.size(), std::size_t(kReports));
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], double(i + 1));
  EXPECT_EQ(rec.batches.size() - batches_before, std::size_t(kReports));
  // Reads are at least 50 ms apart while the stream flows (a pause in the sender costs one
  // more, read at once when the stream resumes): a slow VM lengthens the stream and the bound.
  const auto reads = drv.counters().reads - reads_before;
  const auto intervals = std::uint64_t((ended - began) / 50ms);
  EXPECT_LE(reads, 2 * intervals + 2) << reads << " reads for " << kReports << " reports in "
                                      << std::chrono::duration<double>(ended - began).count() << " s";
  EXPECT_LT(reads, std::uint64_t(kReports));
  // Quiet for longer than the interval, then one press: read at once, in a read of its own.
  run_until(loop, [] { return false; }, 1s);
  const auto quiet_reads = drv.counters().reads;
  dev.input(joystick_report(0x01, 0x88, kReports, 0));
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(b1) == 1.0; }));
  EXPECT_EQ(drv.counters().reads, quiet_reads + 1);
  drv.stop();
}

// read_every_ms across an unplug: the device vanishes while a paced read is pending, comes
// back, and its next stream is read in order and still paced (a wait armed for the old node
// reads nothing of the new one).
TEST(HidDriverInKernel, ReadEveryUnplugWhilePacedThenReplugReadsTheNewStreamInOrder) {
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-PACEPLUG");
  dev.set_state(joystick_report(0, 0x88, 0, 0));
  boost::asio::io_context loop;
  Recorder rec;
  auto settings = leonardo("PB-PACEPLUG");
  settings.read_every = 50ms;
  HidDriver drv("quadrant", settings);
  auto x = id(drv.bind_input("axis.X.raw"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online && rec.last(x).has_value(); }));
  dev.input(joystick_report(0, 0x88, 7, 0));
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(x) == 7.0; }));  // read: the next read is 50 ms away
  dev.destroy();
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::offline; })) << "no offline after unplug";
  dev.set_state(joystick_report(0, 0x88, 0, 0));
  dev.create();
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online && rec.last(x) == 0.0; }))
      << "no online after replug";
  const std::size_t from = rec.samples.size();
  const auto reads_before = drv.counters().reads;
  constexpr std::uint16_t kReports = 60;
  const auto began = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point ended;
  std::thread lever([&] {
    for (std::uint16_t k = 1; k <= kReports; ++k) {
      dev.input(joystick_report(0, 0x88, k, 0));
      std::this_thread::sleep_for(2ms);
    }
    ended = std::chrono::steady_clock::now();
  });
  const bool all = run_until(loop, [&] { return rec.last(x) == double(kReports); });
  lever.join();
  ASSERT_TRUE(all) << "the lever read " << rec.last(x).value_or(-1);
  std::vector<double> seen;
  for (std::size_t i = from; i < rec.samples.size(); ++i)
    if (rec.samples[i].channel == x) seen.push_back(rec.samples[i].value);
  ASSERT_EQ(seen.size(), std::size_t(kReports));
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], double(i + 1));
  const auto reads = drv.counters().reads - reads_before;
  EXPECT_LE(reads, 2 * std::uint64_t((ended - began) / 50ms) + 2) << reads << " reads for " << kReports << " reports";
  drv.stop();
}

// A device that refuses GET_REPORT is read from its first report, and the log says so once.
TEST(HidDriverInKernel, ADeviceRefusingGetReportIsReadFromItsFirstReportAndSaysSoOnce) {
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-NOGET");
  dev.refuse_get_report(true);
  boost::asio::io_context loop;
  Recorder rec;
  HidDriver drv("stick", leonardo("PB-NOGET"));
  auto x = id(drv.bind_input("axis.X.raw"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; }));
  ASSERT_EQ(rec.faults.size(), 1u);
  EXPECT_NE(rec.faults[0].find("does not answer GET_REPORT for input report 3"), std::string::npos) << rec.faults[0];
  EXPECT_FALSE(rec.last(x).has_value());  // unknown until the device says
  dev.input(joystick_report(0, 0x88, 321, 0));
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(x).has_value(); }));
  EXPECT_EQ(rec.last(x), 321.0);
  dev.destroy();
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::offline; }));
  dev.create();
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; }));
  EXPECT_EQ(rec.faults.size(), 1u);  // once, not at every reconnect
  drv.stop();
}

// What the kernel logged (dmesg), for what hid-core says about a report.
std::string kernel_log() {
  std::string out;
  if (FILE* p = ::popen("dmesg 2>/dev/null", "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

// Issue 13, point 7: a short input report was dropped silently. hid-core used to zero-fill a
// short report and pass it on to hidraw; recent stable kernels (the 6.1 series included) drop
// it with "Event data for report N was too short" before hidraw sees it. Either way the driver
// does what the kernel did: a short report that reaches it is read zero-filled, counted and
// said once (the status line's last error shows it); one the kernel dropped never arrives, and
// nothing is delivered or counted for it. The zero-fill itself is tested on the decoder.
TEST(HidDriverInKernel, AShortReportIsReadZeroFilledOrDroppedAsTheKernelDoes) {
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-SHORT");
  boost::asio::io_context loop;
  Recorder rec;
  HidDriver drv("stick", leonardo("PB-SHORT"));
  auto b1 = id(drv.bind_input("button.1"));
  auto x = id(drv.bind_input("axis.X.raw"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; }));
  dev.input(joystick_report(0, 0x88, 900, 0));
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(x) == 900.0; }));
  const auto faults = rec.faults.size();  // GET_REPORT had nothing to answer at open
  dev.input({0x03, 0x01, 0x00, 0x00});  // 3 data bytes of 27: button 1, the axes missing
  // A whole report after it (X 901): once that is read, the short one was read or dropped.
  dev.input(joystick_report(0x00, 0x88, 901, 0));
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(x) == 901.0; }));
  const bool kernel_dropped = kernel_log().find("was too short") != std::string::npos;
  std::printf("the kernel %s the short report\n", kernel_dropped ? "dropped" : "passed on");
  if (kernel_dropped) {
    EXPECT_EQ(drv.short_reports(), 0u);
    EXPECT_EQ(rec.faults.size(), faults);
    EXPECT_EQ(rec.count(b1), 1u) << "nothing from the dropped report";
    return drv.stop();
  }
  EXPECT_EQ(drv.short_reports(), 1u);
  ASSERT_EQ(rec.faults.size(), faults + 1);
  EXPECT_NE(rec.faults.back().find("input report 3 has 3 data bytes, the descriptor says 27"), std::string::npos)
      << rec.faults.back();
  // Read zero-filled: button 1 on, X at 0 (not its last value), then the whole report again.
  std::vector<double> xs;
  for (const auto& smp : rec.samples)
    if (smp.channel == x) xs.push_back(smp.value);
  EXPECT_EQ(xs, (std::vector<double>{900, 0, 901}));
  EXPECT_EQ(rec.count(b1), 3u);  // 0, 1 (the short report), 0
  dev.input({0x03, 0x00, 0x00});
  ASSERT_TRUE(run_until(loop, [&] { return drv.short_reports() == 2; }));
  EXPECT_EQ(rec.faults.size(), faults + 1);  // counted, said once
  EXPECT_GE(drv.counters().errors, 2u);
  drv.stop();
}

TEST(HidDriverInKernel, UnknownChannelNamesTheDeviceAndWhatIsValid) {
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-NAMES");
  ASSERT_TRUE(wait_for_serial("PB-NAMES"));
  HidDriver drv("stick", leonardo("PB-NAMES"));
  auto r = drv.bind_input("button.40");
  ASSERT_TRUE(std::holds_alternative<std::string>(r));
  const auto& e = std::get<std::string>(r);
  EXPECT_NE(e.find("device 'stick'"), std::string::npos) << e;
  EXPECT_NE(e.find("'button.40'"), std::string::npos) << e;
  EXPECT_NE(e.find("valid: button.1..32, hat.1, hat.2, axis.X"), std::string::npos) << e;
  EXPECT_TRUE(std::holds_alternative<std::string>(drv.bind_output("axis.X")));  // an input, not an output
}

TEST(HidDriverInKernel, BindingsMadeBeforePlugAreCheckedWhenItAppears) {
  boost::asio::io_context loop;
  Recorder rec;
  HidDriver drv("late", leonardo("PB-LATE"));
  EXPECT_TRUE(std::holds_alternative<ChannelId>(drv.bind_input("axis.X")));
  EXPECT_TRUE(std::holds_alternative<ChannelId>(drv.bind_input("button.40")));  // plausible, not there
  EXPECT_TRUE(std::holds_alternative<std::string>(drv.bind_input("axle.X")));   // not a HID name
  drv.start(loop, rec);
  EXPECT_EQ(drv.state(), DeviceState::offline);
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-LATE");
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::degraded; }));
  EXPECT_NE(rec.states.back().second.find("no channel button.40"), std::string::npos) << rec.states.back().second;
  drv.stop();
}

TEST(HidDriverInKernel, ABindingMadeWhileOnlineIsDeliveredFromTheNextReport) {
  // The web console binds every channel a device lists once it is online (for learn): the
  // new binding is decoded from the next report on, its first value delivered even when it
  // did not change, and the bindings made before keep theirs (only changes).
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-BIND");
  boost::asio::io_context loop;
  Recorder rec;
  HidDriver drv("stick", leonardo("PB-BIND"));
  auto x = id(drv.bind_input("axis.X.raw"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; })) << "never online";
  dev.input(joystick_report(0x00, 0x88, 1000, 1234));
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(x) == 1000.0; }));
  const auto x_samples = rec.count(x);
  auto rz = id(drv.bind_input("axis.RZ.raw"));
  auto b2 = id(drv.bind_input("button.2"));
  EXPECT_NE(rz, x);
  dev.input(joystick_report(0x00, 0x88, 1000, 1234));  // nothing changed on the device
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(rz).has_value() && rec.last(b2).has_value(); }));
  EXPECT_EQ(rec.last(rz), 1234.0);
  EXPECT_EQ(rec.last(b2), 0.0);
  EXPECT_EQ(rec.count(x), x_samples);  // not delivered again
  dev.input(joystick_report(0x02, 0x88, 1001, 1300));
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(rz) == 1300.0 && rec.last(b2) == 1.0 && rec.last(x) == 1001.0; }));
  EXPECT_EQ(rec.count(rz), 2u);
  drv.stop();
}

TEST(HidDriverInKernel, TwoNamesOfOneFieldBothDeliver) {
  // A vendor page with one usage repeated (a cockpit board's 4 encoder bytes): its channels
  // are usage.0xff00.0x0021, .2, .3, .4, and usage.0xff00.0x0021.1 names the first too. The
  // panel binds it by .1, the web console binds what the device lists (no .1): both deliver.
  const std::vector<std::uint8_t> vendor = {
      0x06, 0x00, 0xff,  // Usage Page (vendor 0xff00)
      0x09, 0x01,        // Usage (0x01)
      0xa1, 0x01,        // Collection (Application)
      0x09, 0x21,        //   Usage (0x21)
      0x15, 0x00,        //   Logical Minimum (0)
      0x26, 0xff, 0x00,  //   Logical Maximum (255)
      0x75, 0x08,        //   Report Size (8)
      0x95, 0x04,        //   Report Count (4)
      0x81, 0x02,        //   Input (Data, Variable, Absolute)
      0xc0,              // End Collection
  };
  UhidDevice dev(vendor, 0x1209, 0x0001, "pb vendor board", "PB-ALIAS");
  ASSERT_TRUE(wait_for_serial("PB-ALIAS"));
  boost::asio::io_context loop;
  Recorder rec;
  HidSettings s;
  s.match.vid = 0x1209;
  s.match.pid = 0x0001;
  s.match.serial = "PB-ALIAS";
  HidDriver drv("board", s);
  auto first = id(drv.bind_input("usage.0xff00.0x0021.1"));
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; })) << rec.states.back().second;
  auto console = id(drv.bind_input("usage.0xff00.0x0021"));  // bound once online, as the console does
  EXPECT_NE(console, first);
  dev.input({0x80, 0x01, 0x02, 0x03});
  ASSERT_TRUE(run_until(loop, [&] { return rec.last(console).has_value() && rec.last(first).has_value(); }));
  EXPECT_EQ(rec.last(first), rec.last(console));
  EXPECT_NEAR(*rec.last(console), 128.0 / 255.0, 1e-9);
  dev.input({0x40, 0x01, 0x02, 0x03});
  ASSERT_TRUE(run_until(loop, [&] { return rec.count(first) == 2 && rec.count(console) == 2; }))
      << "first " << rec.count(first) << ", console " << rec.count(console);
  EXPECT_EQ(rec.last(first), rec.last(console));
  drv.stop();
}

// What `devices --channels` lists for the device that is there, `check --devices` accepts:
// a TWCS-style vendor block of 44 bytes under one usage (listed usage.0xff00.0x0021.1..44, each
// with .raw) and the joystick's buttons and axes, every name offered by the open driver.
TEST(HidDriverInKernel, TheOpenDeviceOffersEveryNameTheListingShows) {
  std::vector<std::uint8_t> twcs = {0x05, 0x01, 0x09, 0x04, 0xa1, 0x01, 0x85, 0x01,
                                    0x09, 0x30, 0x15, 0x00, 0x26, 0xff, 0x03, 0x75, 0x10, 0x95, 0x01, 0x81, 0x02,
                                    0x05, 0x09, 0x19, 0x01, 0x29, 0x0e, 0x25, 0x01, 0x75, 0x01, 0x95, 0x0e, 0x81, 0x02,
                                    0x95, 0x02, 0x81, 0x01, 0x85, 0x02,
                                    0x06, 0x00, 0xff, 0x09, 0x21, 0x15, 0x00, 0x26, 0xff, 0x00, 0x75, 0x08, 0x95, 44,
                                    0x81, 0x02, 0xc0};
  UhidDevice dev(twcs, 0x044f, 0xb687, "pb TWCS-style throttle", "PB-TWCS");
  ASSERT_TRUE(wait_for_serial("PB-TWCS"));
  boost::asio::io_context loop;
  Recorder rec;
  HidSettings s;
  s.match.vid = 0x044f;
  s.match.serial = "PB-TWCS";
  HidDriver drv("throttle", s);
  id(drv.bind_input("usage.0xff00.0x0021.1"));  // as a user pastes it from the listing
  drv.start(loop, rec);
  ASSERT_TRUE(run_until(loop, [&] { return drv.state() == DeviceState::online; })) << rec.states.back().second;
  auto parsed = parse_report_descriptor(twcs);
  ASSERT_TRUE(parsed.descriptor);
  std::size_t checked = 0;
  for (const auto& line : list_channels(*parsed.descriptor)) {
    const auto dir = line.direction == "in" ? drivers::Direction::input : drivers::Direction::output;
    for (const auto& name : expand_listed_names(line.names)) {
      EXPECT_TRUE(drv.offers(name, dir)) << name << " (listed as " << line.names << ")";
      if (line.detail.find("NAME.raw") != std::string::npos) {
        EXPECT_TRUE(drv.offers(name + ".raw", dir)) << name;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 1u + 14u + 44u);
  EXPECT_FALSE(drv.offers("usage.0xff00.0x0021.45", drivers::Direction::input));
  drv.stop();
}

TEST(HidDriverInKernel, DevicesListingShowsIdsSerialAndChannels) {
  UhidDevice dev(testdata::arduino_joystick_library, leonardo_vid, leonardo_pid, "Arduino Leonardo", "PB-LIST");
  ASSERT_TRUE(wait_for_serial("PB-LIST"));
  std::optional<HidDeviceInfo> found;
  for (auto& d : list_hid_devices())
    if (d.serial == "PB-LIST") found = d;
  ASSERT_TRUE(found);
  EXPECT_EQ(found->vid, leonardo_vid);
  EXPECT_EQ(found->pid, leonardo_pid);
  EXPECT_EQ(found->usage_page, 0x01);
  EXPECT_EQ(found->usage, 0x04);
  EXPECT_EQ(found->path.rfind("/dev/hidraw", 0), 0u);
  EXPECT_TRUE(found->error.empty()) << found->error;
  bool has_hat2 = false;
  for (const auto& c : found->channels) has_hat2 = has_hat2 || c.name == "hat.2";
  EXPECT_TRUE(has_hat2);
}

}  // namespace
}  // namespace pb::hid
