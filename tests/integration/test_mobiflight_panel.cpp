// A MobiFlight board (the family's sim twin on a pty, in this process) under the real binary:
// `panelbridge run` drives its 7-segment module and LCD from a sim device's values (text
// outputs, also recorded), and `panelbridge monitor` shows the board live: its state, who it
// is, what it holds, its inputs and what its displays show.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <filesystem>
#include <fstream>
#include <thread>

#include "drivers/mobiflight/twin/board_twin.hpp"
#include "support/child_process.hpp"
#include "support/test_dir.hpp"

namespace pb::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct TwinBoard : ::testing::Test {
  fs::path dir = test::test_dir_path("pb-mf-panel");
  boost::asio::io_context loop;
  std::unique_ptr<mobiflight::BoardTwin> twin;
  std::thread thread;

  void SetUp() override {
    fs::create_directories(dir);
    mobiflight::BoardTwin::Options o;
    o.link = (dir / "usb-Arduino_Mega-if00").string();
    o.config = "1.22.Btn1:16.0.40.42.41.10.1.Com1:7.39.16.2.Lcd1:";
    twin = std::make_unique<mobiflight::BoardTwin>(loop, o);
    thread = std::thread([this] {
      auto work = boost::asio::make_work_guard(loop);
      loop.run();
    });
  }
  void TearDown() override {
    loop.stop();
    thread.join();
    fs::remove_all(dir);
  }
  fs::path panel() {
    const auto p = dir / "panel.yaml";
    std::ofstream(p) << "panel: mf\n"
                        "devices:\n"
                        "  radio: { driver: sim, channels: { com1: { generate: constant, value: 118250 } } }\n"
                        "  mega: { driver: mobiflight, port: " + twin->link() + " }\n"
                        "  rec: { driver: sim }\n"
                        "inputs:\n"
                        "  - { from: radio/com1, to: test/com1 }\n"
                        "  - { from: mega/button.Btn1, to: test/btn, mode: momentary }\n"
                        "outputs:\n"
                        "  - { from: test/com1, to: mega/segment.Com1, format: \"%07.3f\", calibrate: [[0, 0], [1000000, 1000]] }\n"
                        "  - { to: mega/lcd.Lcd1.1, format: \"COM1 {test/com1*0.001:%07.3f}\" }\n"
                        "  - { to: rec/lcd, format: \"COM1 {test/com1*0.001:%07.3f}\" }\n";
    return p;
  }
};

TEST_F(TwinBoard, RunDrivesTheDisplaysAndRecordsTheTexts) {
  const auto rec = dir / "rec.jsonl";
  ChildProcess run({panelbridge_binary(), "run", "--config", panel().string(), "--duration", "3", "--record", rec.string()});
  ASSERT_EQ(run.wait(60s), 0) << run.err();
  EXPECT_NE(run.err().find("device mega online: device 'mega' (mobiflight): board SN-TWN-001"), std::string::npos) << run.err();
  const std::string recorded = ChildProcess::slurp(rec.string());
  EXPECT_NE(recorded.find("\"device\":\"rec\",\"channel\":\"lcd\",\"text\":\"COM1 118.250\""), std::string::npos) << recorded;
  // And at stop, dashes: a display never keeps a number once nobody keeps it true.
  EXPECT_NE(recorded.find("\"device\":\"rec\",\"channel\":\"lcd\",\"text\":\"COM1 ---.---\""), std::string::npos) << recorded;
}

TEST_F(TwinBoard, MonitorShowsTheBoardLive) {
  ChildProcess mon({panelbridge_binary(), "monitor", "--config", panel().string(), "mega", "--duration", "3"});
  ASSERT_EQ(mon.wait(60s), 0) << mon.err();
  const std::string out = mon.out();
  EXPECT_NE(out.find("DEVICE  mega: online"), std::string::npos) << out;
  EXPECT_NE(out.find("board: MobiFlight Mega 'MobiFlight Mega' serial SN-TWN-001, firmware 3.1.1 on " + twin->link() +
                     "; holds: button Btn1, segment Com1, lcd Lcd1"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("mega/button.Btn1"), std::string::npos) << out;
  // monitor writes no output: the displays are listed as what `run` writes to them.
  EXPECT_NE(out.find("  segment.Com1 <- text %07.3f\n"), std::string::npos) << out;
  EXPECT_NE(out.find("  lcd.Lcd1.1 <- text COM1 {test/com1*0.001:%07.3f}\n"), std::string::npos) << out;
}

}  // namespace
}  // namespace pb::test
