// Two real daemons (`panelbridge run`) sharing datarefs through a real mosquitto: the overhead
// panel's lamp-test switch and dimmer knob light and dim the main panel's lamp and backlight.
// The main panel's outputs park when the broker is lost, when the overhead panel dies (its
// Last Will) or stops, and come back when the values do; a main panel started later gets the
// retained values. Judged on the main panel's recording (and its output guarantee).
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "mosquitto_broker.hpp"
#include "support/child_process.hpp"
#include "support/recording_check.hpp"
#include "support/wait_until.hpp"

namespace pb::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using mqtt::testing::MosquittoBroker;

std::string share_section(std::uint16_t port) {
  return "share:\n  mqtt: { broker: \"127.0.0.1:" + std::to_string(port) +
         "\", publish: [cockpit/*], subscribe: [cockpit/*], stale_after: 1 }\n";
}

// The overhead panel: the lamp-test switch goes on at 0.3 s and stays; the dimmer rests at 70 %.
std::string overhead(std::uint16_t port) {
  return "panel: overhead\n"
         "devices:\n"
         "  switches:\n"
         "    driver: sim\n"
         "    channels:\n"
         "      lamp_test: { generate: steps, steps: [[0, 0], [0.3, 1]] }\n"
         "      dimmer: { generate: constant, value: 700 }\n"
         "inputs:\n"
         "  - { from: switches/lamp_test, to: cockpit/lamp_test, mode: momentary }\n"
         "  - { from: switches/dimmer, to: cockpit/dimmer, calibrate: [[0, 0], [1000, 1]] }\n" +
         share_section(port);
}

// The main panel: a lamp lit by the lamp test, a backlight dimmed by the knob; both park at 0.
std::string main_panel(std::uint16_t port) {
  return "panel: main\n"
         "devices:\n"
         "  lamps: { driver: sim, outputs: [lamp.0, backlight.0] }\n"
         "outputs:\n"
         "  - { from: cockpit/lamp_test, to: lamps/lamp.0, threshold: 0.5, park: 0 }\n"
         "  - { from: cockpit/dimmer, to: lamps/backlight.0, calibrate: [[0, 0], [1, 100]], park: 0 }\n" +
         share_section(port);
}

struct Daemon {
  fs::path dir;
  fs::path record;
  std::unique_ptr<ChildProcess> p;
  Daemon(const std::string& name, const std::string& yaml) {
    dir = fs::temp_directory_path() / ("pb-share-" + std::to_string(::getpid()) + "-" + name + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
    std::ofstream(dir / (name + ".yaml")) << yaml;
    record = dir / "out.jsonl";
    p = std::make_unique<ChildProcess>(std::vector<std::string>{
        panelbridge_binary(), "run", "--config", (dir / (name + ".yaml")).string(), "--record", record.string()});
  }
  ~Daemon() {
    if (p) {
      p->signal(SIGKILL);
      p->wait();
    }
    fs::remove_all(dir);
  }
  // The last value written to a channel, or nullopt before any.
  std::optional<double> last(const std::string& channel) const {
    std::optional<double> v;
    std::ifstream in(record);
    for (std::string line; std::getline(in, line);) {
      auto j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_object() && j.value("channel", "") == channel && j.contains("value")) v = j["value"].get<double>();
    }
    return v;
  }
  int stop() {
    p->signal(SIGTERM);
    const int rc = p->wait();
    p.reset();
    return rc;
  }
};

bool wait_until(const std::function<bool()>& done, std::chrono::seconds limit = 20s) {
  return test::wait_until(done, limit, 20ms);
}

void expect_guarantee(const Daemon& d) {
  EXPECT_EQ(recording::describe(recording::check_recording_file(d.record.string())), "") << d.record;
}

// SIGTERM, exit 0, and the output guarantee over all it recorded.
void expect_clean_stop(Daemon& d) {
  EXPECT_EQ(d.stop(), 0);
  expect_guarantee(d);
}

// Every test runs against a broker of its own (skipped where mosquitto is not installed).
struct SharePanels : ::testing::Test {
  void SetUp() override {
    PB_REQUIRE_MOSQUITTO();
    ASSERT_TRUE(broker.start()) << broker.log();
  }
  MosquittoBroker broker;
};

TEST_F(SharePanels, ASwitchOnOnePanelLightsTheOthersLampAndTheDimmerSetsItsBacklight) {
  Daemon b("main", main_panel(broker.port()));
  Daemon a("overhead", overhead(broker.port()));
  ASSERT_TRUE(wait_until([&] { return b.last("lamp.0") == 1.0; })) << a.p->err() << b.p->err();
  ASSERT_TRUE(wait_until([&] { return b.last("backlight.0") == 70.0; })) << b.p->err();
  EXPECT_NE(b.p->err().find("share link: "), std::string::npos) << b.p->err();
  EXPECT_EQ(a.stop(), 0);
  // The overhead panel stopped cleanly ("offline" on its status): the main panel's outputs park.
  ASSERT_TRUE(wait_until([&] { return b.last("lamp.0") == 0.0 && b.last("backlight.0") == 0.0; })) << b.p->err();
  expect_clean_stop(b);
}

TEST_F(SharePanels, TheOthersOutputsParkWhileTheBrokerIsAwayAndComeBackWithIt) {
  Daemon a("overhead", overhead(broker.port()));
  Daemon b("main", main_panel(broker.port()));
  ASSERT_TRUE(wait_until([&] { return b.last("lamp.0") == 1.0; })) << b.p->err();
  broker.kill9();
  ASSERT_TRUE(wait_until([&] { return b.last("lamp.0") == 0.0; })) << "parked while the broker is lost\n" << b.p->err();
  ASSERT_TRUE(broker.start()) << broker.log();
  ASSERT_TRUE(wait_until([&] { return b.last("lamp.0") == 1.0; }, 30s)) << "back with the broker\n" << b.p->err();
  expect_clean_stop(b);
}

TEST_F(SharePanels, APanelKilledLeavesItsWillAndTheOthersOutputsPark) {
  Daemon a("overhead", overhead(broker.port()));
  Daemon b("main", main_panel(broker.port()));
  ASSERT_TRUE(wait_until([&] { return b.last("lamp.0") == 1.0; })) << b.p->err();
  a.p->signal(SIGKILL);  // no goodbye: the broker publishes its will after the keepalive
  a.p->wait();
  a.p.reset();
  ASSERT_TRUE(wait_until([&] { return b.last("lamp.0") == 0.0; }, 30s)) << b.p->err();
  expect_clean_stop(b);
}

TEST_F(SharePanels, APanelStartedLaterGetsTheRetainedValues) {
  Daemon a("overhead", overhead(broker.port()));
  std::this_thread::sleep_for(1s);  // the subject: the values were given before the main panel ran
  Daemon b("main", main_panel(broker.port()));
  ASSERT_TRUE(wait_until([&] { return b.last("lamp.0") == 1.0 && b.last("backlight.0") == 70.0; })) << b.p->err();
  expect_clean_stop(b);
}

// `check --devices` connects to the broker (publishing nothing) and says what is given and taken;
// a broker that is not there is an error at share.mqtt.broker's line.
TEST_F(SharePanels, CheckDevicesReachesTheBrokerAndSaysWhatIsGivenAndTaken) {
  const auto dir = fs::temp_directory_path() / ("pb-share-check-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "overhead.yaml") << overhead(broker.port());
  ChildProcess ok({panelbridge_binary(), "check", "--devices", (dir / "overhead.yaml").string()});
  EXPECT_EQ(ok.wait(), 0) << ok.err();
  EXPECT_NE(ok.out().find("share link (mqtt): the broker at 127.0.0.1:" + std::to_string(broker.port()) +
                          " accepts this panel; gives 2 (cockpit/lamp_test, cockpit/dimmer), takes 0 (none)"),
            std::string::npos)
      << ok.out() << ok.err();
  broker.kill9();
  ChildProcess refused({panelbridge_binary(), "check", "--devices", (dir / "overhead.yaml").string()});
  EXPECT_EQ(refused.wait(), 2);
  EXPECT_NE(refused.err().find("overhead.yaml:12:"), std::string::npos) << refused.err();
  EXPECT_NE(refused.err().find("error: share link: "), std::string::npos) << refused.err();
  EXPECT_NE(refused.err().find("(--devices)"), std::string::npos) << refused.err();
  fs::remove_all(dir);
}

// `monitor --share` beside the running panels: what the main panel takes, who gives it, its
// value; two panels giving one dataref are named together, there and in both daemons' logs.
TEST_F(SharePanels, MonitorShowsWhoGivesWhatAndTwoPanelsGivingOneDatarefAreBothNamed) {
  Daemon a("overhead", overhead(broker.port()));
  std::string second = overhead(broker.port());
  second.replace(second.find("panel: overhead"), 15, "panel: pedestal");
  Daemon a2("pedestal", second);
  Daemon b("main", main_panel(broker.port()));
  ASSERT_TRUE(wait_until([&] { return b.last("lamp.0") == 1.0; })) << b.p->err();
  ASSERT_TRUE(wait_until([&] {
    return a.p->err().find("cockpit/lamp_test is given by several panels: overhead, pedestal") != std::string::npos &&
           a2.p->err().find("cockpit/lamp_test is given by several panels: overhead, pedestal") != std::string::npos;
  })) << a.p->err() << a2.p->err();
  ChildProcess m({panelbridge_binary(), "monitor", "--config", (b.dir / "main.yaml").string(), "--share", "--duration",
                  "3"});
  ASSERT_EQ(m.wait(), 0) << m.err();
  const auto out = m.out();
  EXPECT_NE(out.find("\nSHARE   connected to 127.0.0.1:" + std::to_string(broker.port())), std::string::npos) << out;
  EXPECT_NE(out.find("cockpit/lamp_test  SEVERAL: overhead, pedestal"), std::string::npos) << out;
  EXPECT_NE(out.find("1.0000"), std::string::npos) << out;
  EXPECT_NE(m.err().find("cockpit/lamp_test is given by several panels: overhead, pedestal"), std::string::npos)
      << m.err();
  // The monitor left nothing on the broker: the main panel's outputs never saw it.
  expect_clean_stop(b);
}

}  // namespace
}  // namespace pb::test
