// The console in a real browser: Debian's headless Chromium, driven over the DevTools protocol
// by the tests' own client (devtools_client.*), against the real binary running a sim panel.
// The page is used through its own controls (mouse clicks at buttons, typing into fields):
// the channels table and the SVG needle follow the engine (the needle's rotate() is the
// engine's angle for the raw value shown beside it); a learn inserts the control that moved
// into the file; an input calibration captures min, centre and max while the lever moves; an
// output calibration drives the servo in the test mode and captures two dial marks. After each
// save the file on disk is exactly the old one with that edit, and the running panel reloaded
// with it (the RPM shown is the new table's). Closing a tab that holds an output in the test
// mode gives the output back. The view with the servo in the test mode is the README's
// screenshot (PB_CONSOLE_SCREENSHOT=FILE, see scripts/console-screenshot.sh; by default
// BUILD/console.png).
// Skipped, with the reason, only where Chromium is not installed (in CI, PB_CI=1, that fails).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>

#include "devtools_client.hpp"
#include "support/skip_or_fail.hpp"
#include "web_fixture.hpp"

namespace pb::test {
namespace {

using nlohmann::json;

// axis.X: a lever the sim moves slowly between 400 and 700 (whole counts, as an ADC reports);
// axis.Y: a button the sim presses and releases every 2 s, named by nothing yet (learn's).
const std::string kBrowserPanel = console_panel(
    "# the browser test's panel\n"
    "panel: browsertest\n",
    "      axis.X: { generate: sine, min: 400, max: 700, period: 6, resolution: 1 }   # the RPM lever\n"
    "      axis.Y: { generate: square, min: 0, max: 1, period: 2 }\n");

// What the page shows at one moment (one evaluation: rows and needle come from one render).
const char* kShown =
    "(() => {"
    "  const row = document.querySelector('tr[data-channel=\"knobs/axis.X\"]');"
    "  const needle = document.querySelector('.gauge[data-output=\"0\"] .needle');"
    "  if (!row || !needle) return null;"
    "  return {raw: row.children[1].textContent, rpm: row.children[2].textContent,"
    "          transform: needle.getAttribute('transform')}; })()";

double number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end && end != text.c_str() ? v : -1;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The reloads count reaching `n`, and the panel's inputs/outputs as the snapshot shows them.
json reloaded(const WebDaemon& d, int n) {
  return d.wait_for([n](const json& s) { return s.value("reloads", 0) >= n; });
}

class BrowserTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto exe = HeadlessChromium::find();
    if (!exe) PB_SKIP_OR_FAIL("chromium is not installed (apt-get install chromium): the browser test cannot run");
    daemon_ = std::make_unique<WebDaemon>(kBrowserPanel);
    ASSERT_NE(daemon_->port(), 0) << daemon_->log();
    browser_ = std::make_unique<HeadlessChromium>(*exe);
    std::string err;
    ASSERT_TRUE(browser_->start(&err)) << err;
    page_ = browser_->open("http://127.0.0.1:" + std::to_string(daemon_->port()) + "/", 1280, 1000, &err);
    ASSERT_TRUE(page_) << err << browser_->log();
    ASSERT_EQ(page_->wait_for("document.getElementById('link-state')?.textContent === 'live'"), true)
        << "the page did not go live\n" << browser_->log() << daemon_->log();
    ASSERT_FALSE(page_->wait_for(kShown).is_null()) << "no channel row or needle";
  }
  void TearDown() override {
    page_.reset();
    browser_.reset();
    if (daemon_) {
      EXPECT_EQ(daemon_->stop(), 0) << daemon_->log();
    }
  }
  // Waits for the page's message line to contain `what`; its text.
  std::string message_with(const std::string& what) {
    const json v = page_->wait_for("(() => { const t = document.getElementById('message').textContent;"
                                   " return t.includes(" + json(what).dump() + ") ? t : ''; })()");
    return v.is_string() ? v.get<std::string>() : std::string();
  }
  // The raw value of the lever the page shows once it satisfies `condition` (a JavaScript
  // expression of `r`).
  double lever_when(const std::string& condition) {
    const json v = page_->wait_for("(() => { const r = parseFloat(document.getElementById('cal-raw').textContent);"
                                   " return " + condition + " ? r : null; })()");
    return v.is_number() ? v.get<double>() : -1;
  }

  std::unique_ptr<WebDaemon> daemon_;
  std::unique_ptr<HeadlessChromium> browser_;
  std::unique_ptr<CdpSession> page_;
};

TEST_F(BrowserTest, TheNeedleFollowsTheEnginesAngleAndLearnAndBothCalibrationsSaveThroughThePage) {
  WebDaemon& d = *daemon_;
  CdpSession& page = *page_;

  // ---- live: the raw value and the needle, render after render, as the lever moves ----
  std::set<std::string> raws;
  for (int i = 0; i < 400 && raws.size() < 4; ++i) {
    const json shown = page.eval(kShown);
    ASSERT_TRUE(shown.is_object());
    const double raw = number(shown["raw"]);
    std::smatch m;
    const std::string transform = shown["transform"];
    static const std::regex rotate(R"(rotate\(([-0-9.e]+) 50 50\))");
    ASSERT_TRUE(std::regex_match(transform, m, rotate)) << transform;
    // The engine's angle for that raw value (1024 counts -> 3000 RPM -> 270 degrees).
    EXPECT_NEAR(std::stod(m[1]), raw * 3000.0 / 1024.0 * 270.0 / 3000.0, 1e-6) << transform << " for raw " << raw;
    EXPECT_NEAR(number(shown["rpm"]), raw * 3000.0 / 1024.0, 0.5) << shown.dump();  // shown rounded
    raws.insert(shown["raw"].get<std::string>());
  }
  EXPECT_GE(raws.size(), 4u) << "the needle did not move with the lever";

  // ---- learn: Start, the button is pressed by the sim, Pick, name its dataref, insert ----
  page.click("learn-start");
  ASSERT_EQ(page.text("learn-result"), "move the control...");
  // Let the button go both ways after Start (the page's own rows show it).
  const char* button = "document.querySelector('tr[data-channel=\"knobs/axis.Y\"]')?.children[1].textContent";
  const std::string first = page.wait_for(button).get<std::string>();
  ASSERT_EQ(page.wait_for(std::string(button) + " !== " + json(first).dump()), true);
  ASSERT_EQ(page.wait_for(std::string(button) + " === " + json(first).dump()), true);
  page.click("learn-stop");
  const json learned = page.wait_for("document.getElementById('learn-result').textContent.includes('from:')");
  ASSERT_EQ(learned, true) << page.text("learn-result");
  EXPECT_EQ(page.text("learn-result"), "  - from: knobs/axis.Y\n    to: sim/CHANGE/ME\n");  // a button: no calibrate
  page.type("learn-to", "sim/test/button");
  EXPECT_EQ(page.text("learn-result"), "  - from: knobs/axis.Y\n    to: sim/test/button\n");
  page.click("learn-insert");
  EXPECT_NE(message_with("Learn: saved"), "") << page.text("message");
  EXPECT_NE(page.text("message").find("panel reloaded"), std::string::npos) << page.text("message");
  const std::string after_input = "    calibrate: [[0, 0], [1024, 3000]]\n";
  std::string expected = kBrowserPanel;
  expected.insert(expected.find(after_input) + after_input.size() - 1, "\n  - from: knobs/axis.Y\n    to: sim/test/button");
  EXPECT_EQ(slurp_file(d.panel()), expected);
  EXPECT_EQ(slurp_file(d.panel() + ".bak"), kBrowserPanel);
  auto s = reloaded(d, 1);
  ASSERT_EQ(s.value("reloads", 0), 1) << d.log();
  ASSERT_EQ(s["inputs"].size(), 2u);
  EXPECT_EQ(s["inputs"][1]["to"], "sim/test/button");

  // ---- input calibration: min, centre and max captured while the lever moves ----
  // Its list of axes is the reloaded panel's (the learned channel is named axis.Y: an axis too).
  ASSERT_EQ(page.wait_for("document.getElementById('cal-input').options.length === 2"), true);
  page.choose("cal-input", "0");
  ASSERT_GE(lever_when("r < 470"), 0);
  page.click("cal-min");
  ASSERT_GE(lever_when("r > 530 && r < 570"), 0);
  page.click("cal-centre");
  ASSERT_GE(lever_when("r > 630"), 0);
  page.click("cal-max");
  const json points = json::parse(page.text("cal-points"));
  ASSERT_EQ(points.size(), 3u) << points.dump();
  EXPECT_EQ(points[0][1], 0);
  EXPECT_EQ(points[1][1], 1500);
  EXPECT_EQ(points[2][1], 3000);
  EXPECT_LT(points[0][0].get<double>(), points[1][0].get<double>());
  EXPECT_LT(points[1][0].get<double>(), points[2][0].get<double>());
  // The preview: a polyline through the three points.
  EXPECT_EQ(page.eval("document.querySelectorAll('#cal-curve circle').length"), 3);
  page.click("cal-save");
  EXPECT_NE(message_with("Input calibration: saved"), "") << page.text("message");
  auto pair = [](const json& p) { return "[" + p[0].dump() + ", " + p[1].dump() + "]"; };
  const std::string new_input_cal =
      "    calibrate: [" + pair(points[0]) + ", " + pair(points[1]) + ", " + pair(points[2]) + "]\n";
  expected = replaced(expected, after_input, new_input_cal);
  EXPECT_EQ(slurp_file(d.panel()), expected);
  s = reloaded(d, 2);
  ASSERT_EQ(s.value("reloads", 0), 2) << d.log();
  EXPECT_EQ(s["inputs"][0]["calibrate"], points);
  // The running panel reads the lever through the new table: the RPM the page shows beside
  // each raw value is the new table's (once the reload reached the page), render after render.
  const std::string new_rpm =
      "((raw) => { const p = " + points.dump() + ";"
      " if (raw <= p[0][0]) return p[0][1]; if (raw >= p[2][0]) return p[2][1];"
      " const i = raw < p[1][0] ? 0 : 1;"
      " return p[i][1] + (raw - p[i][0]) * (p[i + 1][1] - p[i][1]) / (p[i + 1][0] - p[i][0]); })";
  const std::string matches = "(() => { const s = " + std::string(kShown) + "; if (!s) return false;"
                              " return Math.abs(parseFloat(s.rpm) - " + new_rpm + "(parseFloat(s.raw))) <= 0.5; })()";
  ASSERT_EQ(page.wait_for(matches), true) << page.eval(kShown).dump();
  for (int i = 0; i < 20; ++i) EXPECT_EQ(page.eval(matches), true) << page.eval(kShown).dump();
  EXPECT_EQ(page.eval("document.getElementById('cal-save').disabled"), true);  // saved: nothing left to save

  // ---- output calibration: the servo in the test mode, two dial marks, save ----
  page.choose("out-select", "0");
  page.click("out-test");
  ASSERT_EQ(page.wait_for("document.getElementById('out-device').textContent.includes('(test mode)')"), true);
  ASSERT_EQ(page.wait_for("!document.getElementById('out-slider').disabled"), true);
  page.slide("out-slider", 1100);
  ASSERT_EQ(page.wait_for("document.getElementById('out-device').textContent === '1100 (test mode)'"), true)
      << page.text("out-device");
  page.type("out-mark", "0");
  page.click("out-capture");
  page.slide("out-slider", 1900);
  ASSERT_EQ(page.wait_for("document.getElementById('out-device').textContent === '1900 (test mode)'"), true);
  page.choose("out-step", "10");
  for (int i = 0; i < 3; ++i) {  // the +/- steps: 1900 -> 1930 -> 1920 -> 1930
    page.click(i == 1 ? "out-minus" : "out-plus");
    const std::string want = i == 0 ? "1910" : i == 1 ? "1900" : "1910";
    ASSERT_EQ(page.wait_for("document.getElementById('out-device').textContent === '" + want + " (test mode)'"), true)
        << page.text("out-device");
  }
  s = d.snapshot();
  EXPECT_EQ(s["outputs"][0]["testing"], true);
  EXPECT_EQ(s["outputs"][0]["device_value"], 1910.0);  // the daemon's servo is where the page says
  page.type("out-mark", "270");
  page.click("out-capture");
  EXPECT_EQ(page.text("out-pairs"), "[[0,1100],[270,1910]]");
  // The README's screenshot: the console with an output in the test mode.
  const std::string png = page.screenshot_png(true);
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const char* shot = std::getenv("PB_CONSOLE_SCREENSHOT");
  std::ofstream(shot && *shot ? shot : PB_BINARY_DIR "/console.png", std::ios::binary) << png;

  page.click("out-save");
  EXPECT_NE(message_with("Output calibration: saved"), "") << page.text("message");
  expected = replaced(expected, "calibrate: [[0, 1000], [270, 2000]]   # guessed",
                      "calibrate: [[0, 1100], [270, 1910]]   # guessed");
  EXPECT_EQ(slurp_file(d.panel()), expected);
  s = reloaded(d, 3);
  ASSERT_EQ(s.value("reloads", 0), 3) << d.log();
  EXPECT_EQ(s["outputs"][0]["calibrate"], json::parse("[[0,1100],[270,1910]]"));
  EXPECT_EQ(page.eval("document.getElementById('out-save').disabled"), true);
  // Out of the test mode, the servo follows the lever again through the new table.
  s = d.wait_for([](const json& s) { return s["outputs"][0]["testing"] == false; });
  EXPECT_EQ(s["outputs"][0]["testing"], false);
  EXPECT_EQ(d.count_in_log("reloaded:"), 3u) << d.log();

  // ---- closing the page ends its test mode: the servo goes back to the lever ----
  std::string err;
  auto tab = browser_->open("http://127.0.0.1:" + std::to_string(d.port()) + "/", 1280, 1000, &err);
  ASSERT_TRUE(tab) << err;
  ASSERT_EQ(tab->wait_for("document.getElementById('link-state')?.textContent === 'live'"), true);
  ASSERT_EQ(tab->wait_for("document.getElementById('out-select').options.length === 2"), true);
  tab->choose("out-select", "0");
  tab->click("out-test");
  ASSERT_EQ(tab->wait_for("!document.getElementById('out-slider').disabled"), true);
  tab->slide("out-slider", 950);
  s = d.wait_for([](const json& s) { return s["outputs"][0]["device_value"] == 950.0; });
  ASSERT_EQ(s["outputs"][0]["testing"], true);
  const auto returns = d.count_in_log("back from the test mode");
  browser_->close(*tab);
  s = d.wait_for([](const json& s) { return s["outputs"][0]["testing"] == false && s["outputs"][0]["device_value"] > 1000.0; });
  EXPECT_EQ(s["outputs"][0]["testing"], false) << s.dump();
  EXPECT_EQ(d.count_in_log("back from the test mode"), returns + 1) << d.log();
}

}  // namespace
}  // namespace pb::test
