// Text outputs in a running panel: datarefs formatted onto a display channel (a sim device
// records the texts), with the freshness rules of every output: dashes (or the park text)
// while a value is unknown or stale, never a number nobody measured; rewritten when the device
// comes back; dashes at stop; a reload keeps the display as it is while the new values come.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include "runtime_fixture.hpp"

namespace pb::daemon {
namespace {

using namespace std::chrono_literals;

const char* kPanel = R"(panel: t
devices:
  radio: { driver: sim, channels: { freq: { generate: none }, hdg: { generate: none } } }
  display: { driver: sim }
inputs:
  - { from: radio/freq, to: sim/com1 }
  - { from: radio/hdg, to: sim/hdg }
outputs:
  - { from: sim/com1, to: display/segment.Com1, format: "%07.3f", calibrate: [[0, 0], [1000000, 1000]] }
  - to: display/lcd.Lcd1
    format: ["COM1 {sim/com1*0.001:%07.3f}", "HDG {sim/hdg:%03.0f} {sim/xp/alt:%5.0f}"]
  - { from: sim/hdg, to: display/segment.Hdg, format: "%03.0f", park: "" }
  - { from: sim/xp/alt, to: display/segment.Alt, format: "%5.0f" }
  - { from: sim/xp/alt, to: display/segment.Alt2, format: "%5.0f", park: "" }
)";

struct TextFixture : Fixture {
  std::unique_ptr<PanelRuntime> make(bool sim_link = false) { return Fixture::make(kPanel, sim_link); }
  void start(bool sim_link = false) {
    rt = make(sim_link);
    rt->start();
    spin(20ms);
  }
  std::vector<std::string> texts(const std::string& channel) {
    std::vector<std::string> out;
    for (const auto& r : recorder->records())
      if (r.channel == channel && r.text) out.push_back(*r.text);
    return out;
  }
};

TEST_F(TextFixture, UnknownIsDashesOrTheParkTextThenTheFormattedValue) {
  start(true);  // with a sim link: what the sim sends is unknown until it comes
  EXPECT_EQ(texts("segment.Alt"), (std::vector<std::string>{"-----"}));
  EXPECT_EQ(texts("segment.Alt2"), (std::vector<std::string>{""}));  // park: "" blanks it
  // The radio's channels report their state when the device starts: measured, so shown.
  EXPECT_EQ(texts("segment.Com1"), (std::vector<std::string>{"000.000"}));
  EXPECT_EQ(texts("lcd.Lcd1"), (std::vector<std::string>{"COM1 000.000\nHDG 000 -----"}));  // each field by its own freshness
  sim("radio").inject("freq", 118250);
  spin(20ms);
  EXPECT_EQ(texts("segment.Com1").back(), "118.250");
  EXPECT_EQ(texts("lcd.Lcd1").back(), "COM1 118.250\nHDG 000 -----");
  rt->on_sim_value("sim/xp/alt", 12000);
  spin(20ms);
  EXPECT_EQ(texts("segment.Alt").back(), "12000");
  EXPECT_EQ(texts("segment.Alt2").back(), "12000");
  EXPECT_EQ(texts("lcd.Lcd1").back(), "COM1 118.250\nHDG 000 12000");
  const auto n = texts("segment.Com1").size();
  sim("radio").inject("hdg", 8);  // Com1 does not read it: not written again
  spin(20ms);
  EXPECT_EQ(texts("segment.Com1").size(), n);
  EXPECT_EQ(texts("segment.Hdg").back(), "008");
}

TEST_F(TextFixture, AStaleValueIsNeverShownThenComesBackWhenMeasured) {
  start();
  sim("radio").inject("freq", 121500);
  spin(20ms);
  ASSERT_EQ(texts("segment.Com1").back(), "121.500");
  sim("radio").report_stale("freq");
  spin(20ms);
  EXPECT_EQ(texts("segment.Com1").back(), "---.---");
  sim("radio").inject("freq", 121500);  // the same value, measured again
  spin(20ms);
  EXPECT_EQ(texts("segment.Com1").back(), "121.500");
}

TEST_F(TextFixture, SimDatarefsAreSubscribedAndGoStaleWithTheSim) {
  start(true);
  auto subscribed = rt->sim_datarefs();
  EXPECT_NE(std::find(subscribed.begin(), subscribed.end(), "sim/xp/alt"), subscribed.end());
  rt->on_sim_state(true, "");
  sim("radio").inject("hdg", 90);
  rt->on_sim_value("sim/xp/alt", 4500);
  spin(20ms);
  EXPECT_EQ(texts("lcd.Lcd1").back(), "COM1 000.000\nHDG 090  4500");
  rt->on_sim_state(false, "no data for 2 s");
  spin(20ms);
  EXPECT_EQ(texts("lcd.Lcd1").back(), "COM1 000.000\nHDG 090 -----");
  EXPECT_EQ(texts("segment.Alt").back(), "-----");
}

TEST_F(TextFixture, StopShowsDashesNotTheLastNumber) {
  start();
  sim("radio").inject("freq", 118250);
  spin(20ms);
  rt->stop();
  EXPECT_EQ(texts("segment.Com1").back(), "---.---");
  EXPECT_EQ(texts("segment.Hdg").back(), "");
}

TEST_F(TextFixture, AReloadKeepsTheDisplayWhileTheNewValuesCome) {
  start(true);
  rt->on_sim_value("sim/xp/alt", 4500);
  spin(20ms);
  ASSERT_EQ(texts("segment.Alt").back(), " 4500");
  const auto before = texts("segment.Alt").size();
  auto next = handed_over(kPanel, true);
  rt = std::move(next);
  rt->start();
  spin(20ms);
  EXPECT_EQ(texts("segment.Alt").size(), before);  // no flash of dashes while the sim's value is on its way
  rt->on_sim_value("sim/xp/alt", 4600);
  spin(20ms);
  EXPECT_EQ(texts("segment.Alt").back(), " 4600");
}

TEST_F(TextFixture, AChannelThatShowsNoTextIsABuildError) {
  Diagnostics diags;
  auto p = config::load_panel_text(
      "panel: t\ndevices:\n  pwm: { driver: pca9685, bus: /dev/i2c-1 }\noutputs:\n  - { from: sim/x, to: pwm/servo.0, format: \"%d\" }\n",
      "t.yaml", diags);
  ASSERT_TRUE(p) << diags.format();
  EXPECT_FALSE(PanelRuntime::build(*p, loop, {}, diags));
  EXPECT_NE(diags.format().find("t.yaml:5:24: error: device pwm has no text channel 'servo.0'"), std::string::npos) << diags.format();
}

TEST_F(TextFixture, TheViewShowsEachDisplaysText) {
  start();
  sim("radio").inject("freq", 118250);
  spin(20ms);
  bool found = false;
  for (const auto& r : rt->view().outputs)
    if (r.label == "%07.3f -> display/segment.Com1") found = r.state == "\"118.250\"";
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace pb::daemon
