// The X-Plane link's second transport through the real binary (issue 24): the stand-in Web API
// (tests/links/xplane/web/fake_web_api) beside the fake UDP X-Plane, both on 127.0.0.1. Held
// commands begin on press and end on release, at stop, at a reload without their input; after
// a dropped socket or an X-Plane restart (new ids) they are looked up again and nothing is begun
// by itself. A v1 X-Plane, a 403 and an unknown command are said in the log. Texts come over
// the Web API (base64) and over UDP element by element (one missing: dashes).
#include <csignal>

#include "fake_web_api.hpp"
#include "support/child_process.hpp"
#include "support/recording_check.hpp"
#include "support/text_count.hpp"
#include "xplane_panel_fixture.hpp"

namespace pb::test::xp {
namespace {

using xplane::testing::FakeXPlane;
using namespace xplane::web::testing;

const std::string kStarter = "sim/starters/engage_starter_1";
const std::string kIcao = "sim/aircraft/view/acf_ICAO";
const std::string kNavId = "sim/cockpit2/radios/indicators/nav1_nav_id";

Bytes bytes_of(const std::string& s, std::size_t size) {
  Bytes b(s.begin(), s.end());
  b.resize(size, 0);
  return b;
}

// A panel whose key (switches/key) holds the starter; `key_steps` is its generator's
// [[t, v], ...]; `extra` more YAML after the outputs.
std::string panel(std::uint16_t udp_port, std::uint16_t web_port, const std::string& key_steps,
                  const std::string& extra_inputs = "", const std::string& outputs = "") {
  std::string y = "panel: web\n"
                  "sim:\n"
                  "  xplane:\n"
                  "    host: 127.0.0.1\n"
                  "    port: " + std::to_string(udp_port) + "\n"
                  "    stale_after: 1\n";
  if (web_port) y += "    web: { url: \"http://127.0.0.1:" + std::to_string(web_port) + "\" }\n";
  y += "devices:\n"
       "  switches:\n"
       "    driver: sim\n"
       "    channels:\n"
       "      key: { generate: steps, steps: " + key_steps + " }\n"
       "  display: { driver: sim, outputs: [lcd.icao, lcd.nav] }\n"
       "inputs:\n"
       "  - { from: switches/key, command: " + kStarter + ", hold: true }\n" + extra_inputs;
  if (!outputs.empty()) y += "outputs:\n" + outputs;
  return y;
}

struct WebRun {
  Workdir w;
  fs::path cfg, out;
  std::unique_ptr<ChildProcess> p;
  void start(const std::string& yaml) {
    cfg = w.write("p.yaml", yaml);
    out = w.dir / "p.jsonl";
    p = std::make_unique<ChildProcess>(run_recording(cfg.string(), out.string()));
  }
  void reload(const std::string& yaml) {
    w.write("p.yaml", yaml);
    p->signal(SIGHUP);
  }
  // The last text written to display/CHANNEL ("" before any).
  std::string text(const std::string& channel) const {
    std::ifstream in(out);
    std::string line, last;
    while (std::getline(in, line)) {
      auto j = nlohmann::json::parse(line, nullptr, false);
      if (!j.is_discarded() && j.value("device", "") == "display" && j.value("channel", "") == channel &&
          j.contains("text"))
        last = j["text"].get<std::string>();
    }
    return last;
  }
  std::string err() const { return p->err(); }
  void stop() {  // SIGTERM: exits 0
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(), 0) << err();
  }
};

// The fake sim, a fake Web API offering the starter, and the run of a panel around them.
struct StarterRig {
  FakeXPlane sim;
  FakeWebApi api;
  WebRun r;
  StarterRig() { api.add_command(kStarter); }
  // The panel whose key holds the starter from 0.5 s on.
  std::string key_held_from_half_a_second() const { return panel(sim.port(), api.port(), "[[0, 0], [0.5, 1]]"); }
  // The daemon run on `yaml` (by default that panel) until X-Plane holds the starter.
  ::testing::AssertionResult holding_the_starter(const std::string& yaml) {
    r.start(yaml);
    if (wait_until([&] { return api.command_active(kStarter); })) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << r.err();
  }
  ::testing::AssertionResult holding_the_starter() { return holding_the_starter(key_held_from_half_a_second()); }
};

// The stand-in's tables for the text tests: the starter, the aircraft (C172) and NAV1's id.
void add_texts(FakeWebApi& api) {
  api.add_command(kStarter);
  api.add_dataref(kIcao, {.value_type = "data", .value = bytes_of("C172", 40), .is_writable = false});
  api.add_dataref(kNavId, {.value_type = "data", .value = bytes_of("BOS", 150), .is_writable = false});
}

std::size_t changes(const FakeWebApi& api, bool active, CommandCause cause) {
  std::size_t n = 0;
  for (const auto& c : api.command_changes()) n += c.name == kStarter && c.is_active == active && c.cause == cause;
  return n;
}

TEST(WebApiPanel, PressBeginsTheCommandAndReleaseEndsIt) {
  FakeXPlane sim;
  FakeWebApi api;
  api.add_command(kStarter, "Engage starter #1");
  WebRun r;
  r.start(panel(sim.port(), api.port(), "[[0, 0], [0.8, 1], [1.6, 0]]"));
  ASSERT_TRUE(wait_until([&] { return changes(api, true, CommandCause::request) == 1; })) << r.err();
  EXPECT_TRUE(api.command_active(kStarter));
  ASSERT_TRUE(wait_until([&] { return changes(api, false, CommandCause::request) == 1; })) << r.err();
  EXPECT_FALSE(api.command_active(kStarter));
  const auto all = api.command_changes();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_TRUE(all[0].is_active);
  EXPECT_FALSE(all[1].duration.has_value() && *all[1].duration > 0) << "a hold has no duration: it ends when released";
  EXPECT_EQ(sim.commands().size(), 0u) << "a held command is not also fired over UDP";
  r.stop();
  EXPECT_EQ(api.command_changes().size(), 2u);
}

TEST(WebApiPanel, AKeyHeldAtStopIsEndedBeforeTheDaemonExits) {
  StarterRig rig;
  auto& [sim, api, r] = rig;
  ASSERT_TRUE(rig.holding_the_starter());
  r.stop();
  EXPECT_FALSE(api.command_active(kStarter));
  // Ended by the daemon's own request, not only by X-Plane noticing the socket close.
  EXPECT_EQ(changes(api, false, CommandCause::request), 1u) << r.err();
}

TEST(WebApiPanel, AKeyWhoseDeviceGoesOfflineIsEndedAndNotBegunAgainWhenItIsBack) {
  StarterRig rig;
  auto& [sim, api, r] = rig;
  // The key is held from 0.5 s; its device drops out at 1.2 s for 0.8 s and comes back held.
  std::string yaml = rig.key_held_from_half_a_second();
  yaml.replace(yaml.find("  display:"), 0, "    faults: [{ kind: dropout, at: 1.2, duration: 0.8 }]\n");
  ASSERT_TRUE(rig.holding_the_starter(yaml));
  ASSERT_TRUE(wait_until([&] { return !api.command_active(kStarter); })) << r.err();
  EXPECT_EQ(changes(api, false, CommandCause::request), 1u) << "ended by the daemon when the device went offline";
  ASSERT_TRUE(wait_until([&] { return count_of(r.err(), "device switches online") >= 2; })) << r.err();
  std::this_thread::sleep_for(700ms);  // the test's subject: back and still held, nothing is begun
  EXPECT_FALSE(api.command_active(kStarter)) << r.err();
  EXPECT_EQ(changes(api, true, CommandCause::request), 1u) << r.err();
  r.stop();
}

TEST(WebApiPanel, AReloadWithoutTheInputEndsItAndOneWithItKeepsItHeld) {
  StarterRig rig;
  auto& [sim, api, r] = rig;
  const auto held = rig.key_held_from_half_a_second();
  ASSERT_TRUE(rig.holding_the_starter(held));
  r.reload(held);  // the same key, still held: no end, no second begin
  ASSERT_TRUE(wait_until([&] { return count_of(r.err(), "reloaded") >= 1; })) << r.err();
  std::this_thread::sleep_for(500ms);  // the test's subject: nothing follows the reload in that time
  EXPECT_EQ(api.command_changes().size(), 1u) << r.err();
  EXPECT_TRUE(api.command_active(kStarter));
  std::string without = held;
  without.replace(without.find("inputs:\n"), std::string::npos, "inputs: []\n");
  r.reload(without);
  ASSERT_TRUE(wait_until([&] { return !api.command_active(kStarter); })) << r.err();
  EXPECT_EQ(changes(api, false, CommandCause::request), 1u);
  EXPECT_NE(r.err().find(kStarter + " ended: the reloaded panel does not hold it"), std::string::npos) << r.err();
  r.stop();
}

TEST(WebApiPanel, AfterARestartWithNewIdsTheKeyIsLookedUpAgainAndNothingIsBegunByItself) {
  StarterRig rig;
  auto& [sim, api, r] = rig;
  ASSERT_TRUE(rig.holding_the_starter());
  const auto first_id = api.command_id(kStarter);
  const auto lookups = api.request_count("commands");
  api.restart();  // every hold released, new ids
  ASSERT_NE(api.command_id(kStarter), first_id);
  ASSERT_TRUE(wait_until([&] { return api.request_count("commands") > lookups && api.websocket_clients() == 1; }, 15s))
      << r.err();
  std::this_thread::sleep_for(1s);  // the test's subject: the key is still held, nothing is begun
  EXPECT_FALSE(api.command_active(kStarter)) << r.err();
  EXPECT_EQ(changes(api, true, CommandCause::request), 1u);
  EXPECT_NE(r.err().find("must be released and pressed again"), std::string::npos) << r.err();
  r.stop();
}

TEST(WebApiPanel, ADroppedSocketReleasesTheKeyAndTheReconnectBeginsNothing) {
  StarterRig rig;
  auto& [sim, api, r] = rig;
  ASSERT_TRUE(rig.holding_the_starter());
  const auto upgrades = api.request_count("websocket");
  api.drop_connections();  // as a pulled cable: X-Plane lets go of the command
  ASSERT_TRUE(wait_until([&] { return changes(api, false, CommandCause::disconnect) == 1; })) << r.err();
  ASSERT_TRUE(wait_until([&] { return api.request_count("websocket") > upgrades && api.websocket_clients() == 1; }, 15s))
      << r.err();
  std::this_thread::sleep_for(1s);  // the test's subject: connected again, the key still down, nothing begun
  EXPECT_FALSE(api.command_active(kStarter));
  EXPECT_EQ(changes(api, true, CommandCause::request), 1u) << r.err();
  EXPECT_NE(r.err().find("must be released and pressed again"), std::string::npos) << r.err();
  r.stop();
}

TEST(WebApiPanel, AV1XPlaneAForbiddenOneAndAnUnknownCommandAreSaidPlainly) {
  {
    FakeXPlane sim;
    FakeWebApi api({.api_versions = {"v1"}});
    api.add_command(kStarter);
    WebRun r;
    r.start(panel(sim.port(), api.port(), "[[0, 0], [0.5, 1]]"));
    ASSERT_TRUE(wait_until([&] { return r.err().find("v1") != std::string::npos; })) << r.err();
    EXPECT_NE(r.err().find("12.1.4"), std::string::npos) << "says which X-Plane holds commands\n" << r.err();
    EXPECT_EQ(api.command_changes().size(), 0u);
    r.stop();
  }
  {
    FakeXPlane sim;
    FakeWebApi api({.forbidden = true});
    WebRun r;
    r.start(panel(sim.port(), api.port(), "[[0, 0]]"));
    ASSERT_TRUE(wait_until([&] { return r.err().find("Disable Incoming Traffic") != std::string::npos; })) << r.err();
    std::this_thread::sleep_for(1500ms);  // the test's subject: said once per streak, not per retry
    EXPECT_EQ(count_of(r.err(), "Disable Incoming Traffic"), 1u) << r.err();
    r.stop();
  }
  {
    FakeXPlane sim;
    FakeWebApi api;  // the starter is not one of its commands
    WebRun r;
    r.start(panel(sim.port(), api.port(), "[[0, 0], [0.5, 1]]"));
    ASSERT_TRUE(wait_until([&] { return count_of(r.err(), "X-Plane has no command " + kStarter) == 1; })) << r.err();
    std::this_thread::sleep_for(700ms);  // the test's subject: the key pressed at 0.5 s begins nothing
    EXPECT_EQ(api.command_changes().size(), 0u);
    EXPECT_EQ(count_of(r.err(), "warning: input switches/key: " + kStarter + " not held: X-Plane has no command " + kStarter +
                                    " (release the key and press it again once that is fixed)"),
              1u)
        << "the press says why nothing is held\n"
        << r.err();
    r.stop();
  }
}

TEST(WebApiPanel, TextsComeOverTheWebApiAndTheAircraftIsShown) {
  FakeXPlane sim;
  FakeWebApi api;
  add_texts(api);
  WebRun r;
  r.start(panel(sim.port(), api.port(), "[[0, 0]]", "",
                "  - { from: " + kIcao + ", to: display/lcd.icao, format: \"%-6s|\" }\n"
                "  - { to: display/lcd.nav, format: \"NAV {" + kNavId + ":%4s}\" }\n"));
  ASSERT_TRUE(wait_until([&] { return r.text("lcd.icao") == "C172  |"; })) << r.err();
  ASSERT_TRUE(wait_until([&] { return r.text("lcd.nav") == "NAV  BOS"; })) << r.err();
  EXPECT_NE(r.err().find("aircraft C172 loaded"), std::string::npos) << r.err();
  api.set_value(kIcao, bytes_of("SR22", 40));
  ASSERT_TRUE(wait_until([&] { return r.text("lcd.icao") == "SR22  |"; })) << r.err();
  EXPECT_TRUE(wait_until([&] { return r.err().find("aircraft SR22 loaded") != std::string::npos; })) << r.err();
  // The Web API's socket lost: the texts are not known any more (dashes), then come back.
  api.set_forbidden(true);
  api.drop_connections();
  ASSERT_TRUE(wait_until([&] { return r.text("lcd.nav") == "NAV ----"; })) << r.err();
  api.set_forbidden(false);
  ASSERT_TRUE(wait_until([&] { return r.text("lcd.nav") == "NAV  BOS"; }, 15s)) << r.err();
  r.stop();
}

TEST(WebApiPanel, ATextOverUdpIsShownOnlyWhenEveryElementCame) {
  FakeXPlane sim;
  WebRun r;
  // No Web API: the starter fires once over UDP (check warns); the text comes element by element.
  r.start(panel(sim.port(), 0, "[[0, 0]]", "",
                "  - { from: " + kNavId + ", to: display/lcd.nav, format: \"NAV %s\", length: 4 }\n"));
  ASSERT_TRUE(wait_until([&] { return sim.subscriptions().size() == 4u; })) << r.err();
  for (const auto& [index, s] : sim.subscriptions()) EXPECT_EQ(s.dataref.rfind(kNavId + "[", 0), 0u) << s.dataref;
  sim.set_value(kNavId + "[0]", 'B');
  sim.set_value(kNavId + "[1]", 'O');
  sim.set_value(kNavId + "[2]", 'S');
  // [3] never came: not known.
  std::this_thread::sleep_for(500ms);  // the test's subject: three of four elements show nothing
  EXPECT_TRUE(r.text("lcd.nav") == "" || r.text("lcd.nav") == "NAV ----") << r.text("lcd.nav");
  sim.set_value(kNavId + "[3]", 0);
  ASSERT_TRUE(wait_until([&] { return r.text("lcd.nav") == "NAV BOS"; })) << r.text("lcd.nav") << "\n" << r.err();
  sim.pause_data(true);  // X-Plane silent: stale
  ASSERT_TRUE(wait_until([&] { return r.text("lcd.nav") == "NAV ----"; })) << r.err();
  r.stop();
}

TEST(WebApiPanel, MonitorSimShowsTheWebApiTheAircraftAndTheTexts) {
  FakeXPlane sim;
  FakeWebApi api;
  add_texts(api);
  WebRun r;
  const auto cfg = r.w.write("p.yaml", panel(sim.port(), api.port(), "[[0, 0]]", "",
                                             "  - { to: display/lcd.nav, format: \"NAV {" + kNavId + ":%4s}\" }\n"));
  ChildProcess p({panelbridge_binary(), "monitor", "--config", cfg.string(), "--sim", "--duration", "3"});
  ASSERT_EQ(p.wait(), 0) << p.err();
  const auto out = p.out();
  const std::string at = "127.0.0.1:" + std::to_string(api.port());
  EXPECT_NE(out.find("\nWEB API   connected to " + at + " (X-Plane 12.4.0, API v3)\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\nAIRCRAFT  C172\n"), std::string::npos) << out;
  EXPECT_NE(out.find(kNavId + "  \"BOS\""), std::string::npos) << out;
  EXPECT_EQ(p.err().find("device "), std::string::npos) << "no device opened\n" << p.err();
}

// acf_ICAO over UDP (8 elements), and the animations an aircraft replaces: the C172's scale,
// then the SR22's; at park before the aircraft is known and between the two.
void set_icao(FakeXPlane& sim, const std::string& icao) {
  for (int i = 0; i < 8; ++i)
    sim.set_value(kIcao + "[" + std::to_string(i) + "]", i < static_cast<int>(icao.size()) ? icao[i] : 0);
}

std::vector<double> servo_values(const fs::path& out) {
  std::vector<double> v;
  for (const auto& r : read_records(out, "servo.asi")) v.push_back(r.value);
  return v;
}

TEST(WebApiPanel, AnAircraftSwitchMovesOnlyByTheNewAircraftsAnimation) {
  FakeXPlane sim;
  sim.set_value(kAirspeed, 100.0f);
  Workdir w;
  const auto cfg = w.write("p.yaml",
                           "panel: acft\n"
                           "sim:\n  xplane: { host: 127.0.0.1, port: " + std::to_string(sim.port()) + ", stale_after: 1 }\n"
                           "devices:\n  gauges: { driver: sim, outputs: [servo.asi] }\n"
                           "animations:\n"
                           "  asi: { anim: \"ANIM_begin\\nANIM_rotate 0 0 -1 0 300 0 200 " + kAirspeed + "\\nANIM_end\" }\n"
                           "aircraft:\n"
                           "  SR22:\n"
                           "    asi: { anim: \"ANIM_begin\\nANIM_rotate 0 0 -1 0 300 0 400 " + kAirspeed + "\\nANIM_end\" }\n"
                           "outputs:\n"
                           "  - { from: asi.rotation, to: gauges/servo.asi, calibrate: [[0, 1000], [300, 2000]], park: 0 }\n");
  const auto out = w.dir / "p.jsonl";
  ChildProcess p(run_recording(cfg.string(), out.string()));
  // The airspeed flows, the aircraft is not known: at park (1000 us).
  ASSERT_TRUE(wait_until([&] { return sim.subscriptions().size() == 9u; })) << p.err();
  std::this_thread::sleep_for(500ms);  // the test's subject: the airspeed alone moves nothing
  EXPECT_EQ(servo_values(out), std::vector<double>{1000.0}) << p.err();
  set_icao(sim, "C172");  // not listed: the default scale, 100 kts -> 150 degrees
  ASSERT_TRUE(wait_until([&] { return !servo_values(out).empty() && servo_values(out).back() == 1500.0; })) << p.err();
  const auto before = servo_values(out).size();
  set_icao(sim, "SR22");  // 100 kts -> 75 degrees
  ASSERT_TRUE(wait_until([&] { return servo_values(out).back() == 1250.0; })) << p.err();
  const auto after = servo_values(out);
  for (std::size_t i = before; i < after.size(); ++i) EXPECT_NE(after[i], 1500.0) << "the C172's value after the switch";
  // (A park write between the two is not required: the airspeed that came in the packet that
  // completed the new ICAO was measured in the same X-Plane frame, after the switch.)
  EXPECT_NE(p.err().find("X-Plane: aircraft SR22 loaded"), std::string::npos) << p.err();
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait(), 0) << p.err();
  EXPECT_EQ(recording::describe(recording::check_recording_file(out.string())), "");
}

}  // namespace
}  // namespace pb::test::xp
