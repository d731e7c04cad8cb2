// The web console against the real binary (`panelbridge run --web`), with Beast clients over
// 127.0.0.1: the snapshot and the pushes carry the runtime's values, the token and Origin
// rules hold on a console beyond loopback, bad clients (a malformed request, a 1 MB header, a
// WebSocket flood, a client that never reads) are refused or dropped while the loop goes on
// (the recording keeps the output guarantee), and a save edits the file in place, keeps
// FILE.bak and reloads the panel. The test mode: test_web_test_mode.cpp; the web: section on
// reload: test_web_reload.cpp; a real browser: test_web_browser.cpp.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "support/recording_check.hpp"
#include "mosquitto_broker.hpp"
#include "web_fixture.hpp"

namespace pb::test {
namespace {

using nlohmann::json;

// kWebPanel with its token file in a folder of its own: fresh at the start, removed at the end.
struct TokenPanel {
  explicit TokenPanel(const std::string& folder)
      : dir(std::filesystem::temp_directory_path() / (folder + std::to_string(::getpid()))),
        token_file((dir / "webtest.token").string()),
        panel(kWebPanel + "web: { token_file: " + token_file + " }\n") {
    std::filesystem::remove_all(dir);
  }
  ~TokenPanel() { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;
  std::string token_file;
  std::string panel;
};

TEST(WebConsole, OffUnlessAskedOpensNoSocket) {
  // The same panel without --web: no "web console" line, nothing listening from the daemon.
  const auto dir = std::filesystem::temp_directory_path() / ("pb-web-off-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto panel = (dir / "p.yaml").string();
  std::ofstream(panel) << kWebPanel;
  ChildProcess child({panelbridge_binary(), "run", "--config", panel, "--duration", "1"});
  EXPECT_EQ(child.wait(), 0);
  EXPECT_EQ(child.err().find("web console"), std::string::npos) << child.err();
  std::filesystem::remove_all(dir);
}

// A dataref never measured (the sim's, with X-Plane not there) has no value in the snapshot:
// null, shown as '-' by the page as by the terminal, never a 0 that looks like data.
TEST(WebConsole, AnUnknownDatarefHasNoValue) {
  std::string panel = kWebPanel;
  panel += "  - { from: sim/not/sent, to: gauges/lamp.1, threshold: 1, park: 0 }\n"
           "sim:\n  xplane: { host: 127.0.0.1, port: 9 }\n";
  panel.replace(panel.find("outputs: [servo.0, lamp.0]"), 26, "outputs: [servo.0, lamp.0, lamp.1]");
  WebDaemon d(panel);
  ASSERT_NE(d.port(), 0) << d.log();
  const auto s = d.wait_for([](const json& j) { return j.contains("datarefs") && j["datarefs"].size() == 2; });
  ASSERT_EQ(s["datarefs"].size(), 2u) << s.dump();
  const auto& unknown = s["datarefs"][1];
  EXPECT_EQ(unknown["name"], "sim/not/sent");
  EXPECT_EQ(unknown["freshness"], "unknown");
  EXPECT_TRUE(unknown["value"].is_null()) << unknown.dump();
  EXPECT_FALSE(s["datarefs"][0]["value"].is_null());  // sim/test/rpm, measured
}

// With a share: section the page shows the share link: the broker, what the panel gives.
TEST(WebConsole, TheSnapshotCarriesTheShareLink) {
  PB_REQUIRE_MOSQUITTO();
  mqtt::testing::MosquittoBroker broker;
  ASSERT_TRUE(broker.start()) << broker.log();
  std::string panel = kWebPanel;
  panel += "share:\n  mqtt: { broker: \"127.0.0.1:" + std::to_string(broker.port()) + "\", publish: [sim/test/*] }\n";
  WebDaemon d(panel);
  ASSERT_NE(d.port(), 0) << d.log();
  const auto s = d.wait_for([](const json& j) { return j.contains("share") && j["share"].value("connected", false); });
  ASSERT_TRUE(s.contains("share") && s["share"].is_object()) << s.dump();
  EXPECT_EQ(s["share"]["broker"], "127.0.0.1:" + std::to_string(broker.port()));
  ASSERT_EQ(s["share"]["gives"].size(), 1u) << s.dump();
  EXPECT_EQ(s["share"]["gives"][0]["name"], "sim/test/rpm");
  EXPECT_TRUE(d.snapshot().contains("xplane"));
}

TEST(WebConsole, SnapshotAndPushesCarryTheRuntimesValues) {
  WebDaemon d(kWebPanel);
  ASSERT_NE(d.port(), 0) << d.log();
  const auto s = d.wait_for(settled);
  ASSERT_TRUE(settled(s)) << s.dump();
  EXPECT_EQ(s["panel"], "webtest");
  EXPECT_EQ(s["inputs"][0]["raw"], 512.0);
  EXPECT_EQ(s["inputs"][0]["value"], 1500.0);
  EXPECT_EQ(s["blocks"][0]["angle"], 135.0);
  EXPECT_EQ(s["outputs"][0]["from_value"], 135.0);
  EXPECT_EQ(s["outputs"][0]["kind"], "dial");
  EXPECT_EQ(s["outputs"][1]["kind"], "lamp");
  EXPECT_EQ(s["outputs"][1]["device_value"], 1.0);
  EXPECT_EQ(s["datarefs"][0]["name"], "sim/test/rpm");
  EXPECT_EQ(s["datarefs"][0]["freshness"], "fresh");
  EXPECT_EQ(s["datarefs"][0]["writer"], "input 0");
  // The unmapped channel is seen too (learn), marked as such.
  bool y_seen = false;
  for (const auto& c : s["devices"][0]["channels"])
    if (c["name"] == "axis.Y") y_seen = c["raw"] == 100.0 && c["mapped"] == false;
  EXPECT_TRUE(y_seen) << s["devices"][0].dump();

  WsClient ws;
  std::string err;
  ASSERT_TRUE(ws.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)) << err;
  auto hello = ws.read(5);
  ASSERT_TRUE(hello);
  EXPECT_EQ(json::parse(*hello)["type"], "hello");
  // Ten pushes; coalesced to at most push_hz (30) a second in the daemon's own time: each
  // state's "t" (the runtime's clock when it was built) at least 1/30 s after the previous
  // one's. Judged on those stamps, not on when this client got round to reading them.
  std::vector<double> stamps;
  while (stamps.size() < 10) {
    auto m = ws.read(5);
    ASSERT_TRUE(m);
    auto j = json::parse(*m);
    ASSERT_EQ(j["type"], "state");
    EXPECT_EQ(j["outputs"][0]["device_value"], 1500.0);
    EXPECT_EQ(j["outputs"][0]["from_value"], 135.0);
    EXPECT_EQ(j["inputs"][0]["value"], 1500.0);
    stamps.push_back(j["t"].get<double>());
  }
  for (std::size_t i = 1; i < stamps.size(); ++i)
    EXPECT_GE(stamps[i] - stamps[i - 1], 1.0 / 30 - 1e-9) << "pushes " << i - 1 << " and " << i
                                                          << " closer than 1/30 s: not coalesced";
  // The recording saw the same device value the console shows.
  d.stop();
  const auto writes = recorded_writes(d.record(), "gauges", "servo.0");
  bool wrote_1500 = false;
  for (const auto& w : writes) wrote_1500 = wrote_1500 || w.second == 1500.0;
  EXPECT_TRUE(wrote_1500);
}

TEST(WebConsole, LoopbackConsoleRefusesOtherHostNamesAndCrossSitePosts) {
  WebDaemon d(kWebPanel);
  ASSERT_NE(d.port(), 0) << d.log();
  EXPECT_EQ(http(d.port(), "GET", "/api/snapshot", {{"Host", "rebound.example:80"}}).status, 403);
  EXPECT_EQ(http(d.port(), "GET", "/").status, 200);
  EXPECT_EQ(http(d.port(), "POST", "/api/save", {}, "{}").status, 403);  // no Origin
  EXPECT_EQ(http(d.port(), "POST", "/api/save", {{"Origin", "http://evil.example"}}, "{}").status, 403);
  EXPECT_EQ(http(d.port(), "POST", "/api/save", {{"Origin", d.origin()}}, "{}").status, 400);  // allowed, but empty
  EXPECT_EQ(http(d.port(), "GET", "/api/save").status, 404);  // no state change on GET
  WsClient ws;
  std::string err;
  EXPECT_FALSE(ws.connect(d.port(), "/ws", {{"Origin", "http://evil.example"}}, &err));
  EXPECT_NE(err.find("403"), std::string::npos) << err;
  WsClient none;
  EXPECT_FALSE(none.connect(d.port(), "/ws", {}, &err));
}

TEST(WebConsole, BeyondLoopbackEveryRequestNeedsTheToken) {
  const TokenPanel t("pb-web-token-");
  WebDaemon d(t.panel, {}, {}, "0.0.0.0:0");
  ASSERT_NE(d.port(), 0) << d.log();
  struct stat st{};
  ASSERT_EQ(::stat(t.token_file.c_str(), &st), 0) << d.log();
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  std::string token = slurp_file(t.token_file);
  token.erase(token.find_last_not_of("\n") + 1);
  ASSERT_EQ(token.size(), 64u);

  EXPECT_EQ(http(d.port(), "GET", "/api/snapshot").status, 403);
  EXPECT_EQ(http(d.port(), "GET", "/api/file").status, 403);
  EXPECT_EQ(http(d.port(), "GET", "/api/snapshot", {{"Cookie", "pb_token=" + std::string(64, '0')}}).status, 403);
  EXPECT_EQ(http(d.port(), "GET", "/").status, 303);  // to the login page
  EXPECT_EQ(http(d.port(), "GET", "/login").status, 200);
  EXPECT_EQ(http(d.port(), "GET", "/api/snapshot", {{"Authorization", "Bearer " + token}}).status, 200);
  EXPECT_EQ(http(d.port(), "GET", "/api/snapshot", {{"Cookie", "pb_token=" + token}}).status, 200);
  // The login page's form sets the HttpOnly cookie; a wrong token does not.
  const Headers form{{"Origin", d.origin()}, {"Content-Type", "application/x-www-form-urlencoded"}};
  auto bad = http(d.port(), "POST", "/login", form, "token=" + std::string(64, '1'));
  EXPECT_EQ(bad.status, 303);
  EXPECT_EQ(bad.headers.count("set-cookie"), 0u);
  auto good = http(d.port(), "POST", "/login", form, "token=" + token);
  EXPECT_EQ(good.status, 303);
  EXPECT_EQ(good.headers["set-cookie"], "pb_token=" + token + "; HttpOnly; SameSite=Strict; Path=/");
  WsClient ws;
  std::string err;
  EXPECT_FALSE(ws.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err));
  WsClient ok;
  EXPECT_TRUE(ok.connect(d.port(), "/ws", {{"Origin", d.origin()}, {"Cookie", "pb_token=" + token}}, &err)) << err;
}

// SIGKILL with a page connected, then the daemon started again on the same port (systemd's
// Restart=): the killed run's connections leave the port in TIME_WAIT, which must not keep the
// console from listening there again; the token file is kept, so the pages' cookies still work.
TEST(WebConsole, AfterASigkillTheNextRunListensOnTheSamePortWithTheSameToken) {
  const TokenPanel t("pb-web-kill-");
  std::uint16_t port = 0;
  std::string token;
  {
    WebDaemon killed(t.panel, {}, {}, "0.0.0.0:0");
    ASSERT_NE(killed.port(), 0) << killed.log();
    port = killed.port();
    token = slurp_file(t.token_file);
    const Headers auth{{"Origin", killed.origin()}, {"Cookie", "pb_token=" + token.substr(0, 64)}};
    WsClient page;
    std::string err;
    ASSERT_TRUE(page.connect(port, "/ws", auth, &err)) << err;
    ASSERT_EQ(http(port, "GET", "/api/snapshot", auth).status, 200);
    killed.signal(SIGKILL);
    EXPECT_EQ(killed.stop(), 128 + SIGKILL);
    // The page sees the console go away.
    while (page.read(5)) {
    }
    EXPECT_TRUE(page.closed());
  }
  WebDaemon next(t.panel, {}, {}, "0.0.0.0:" + std::to_string(port));
  ASSERT_EQ(next.port(), port) << next.log();
  EXPECT_EQ(slurp_file(t.token_file), token) << "the token file is kept";
  EXPECT_EQ(http(port, "GET", "/api/snapshot", {{"Cookie", "pb_token=" + token.substr(0, 64)}}).status, 200);
  EXPECT_EQ(next.stop(), 0) << next.log();
}

TEST(WebConsole, BadClientsAreRefusedOrDroppedAndTheLoopGoesOn) {
  WebDaemon d(kWebPanel);
  ASSERT_NE(d.port(), 0) << d.log();
  ASSERT_TRUE(settled(d.wait_for(settled)));
  std::string err;
  auto malformed = raw_http(d.port(), "GARBAGE\r\n\r\n");
  EXPECT_EQ(malformed.status, 400) << malformed.error;
  auto huge = raw_http(d.port(), "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + std::string(1 << 20, 'x') + "\r\n\r\n");
  EXPECT_TRUE(huge.status == 431 || huge.status == 0) << huge.status;  // answered 431, or cut off mid-send
  auto big_body = http(d.port(), "POST", "/api/save", {{"Origin", d.origin()}}, std::string(300 * 1024, 'x'));
  EXPECT_TRUE(big_body.status == 413 || big_body.status == 0) << big_body.status;

  // A flood: far more messages than a page sends; the console closes that connection.
  WsClient flood;
  ASSERT_TRUE(flood.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)) << err;
  for (int i = 0; i < 5000 && !flood.closed(); ++i) flood.send("{\"op\":\"ping\"}");
  bool flood_closed = false;
  for (int i = 0; i < 400 && !flood_closed; ++i) flood_closed = !flood.read(5);
  EXPECT_TRUE(flood_closed);
  // A message over the size limit closes the connection too.
  WsClient big;
  ASSERT_TRUE(big.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)) << err;
  big.send(std::string(64 * 1024, ' '));
  bool big_closed = false;
  for (int i = 0; i < 400 && !big_closed; ++i) big_closed = !big.read(5);
  EXPECT_TRUE(big_closed);

  // A watcher that reads every push from here on (one that stops reading is dropped too).
  WsClient watcher;
  ASSERT_TRUE(watcher.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)) << err;
  // A client that never reads (a tiny receive window): dropped, not waited for.
  WsClient slow;
  ASSERT_TRUE(slow.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err, 2048)) << err;
  // The watcher keeps getting pushes all along, until the daemon counts one client again: the
  // slow one was dropped (its backlog is bounded by a small send buffer and the stall time).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::size_t clients = 0;
  while (std::chrono::steady_clock::now() < until) {
    auto m = watcher.read(5);
    ASSERT_TRUE(m) << "the watcher stopped getting pushes";
    clients = json::parse(*m).value("clients", 0);
    if (clients == 1) break;
  }
  // Not dropped within the limit: fail here (reading the slow client's pushes below would go
  // on until the ctest timeout, as it did once on a loaded machine).
  ASSERT_EQ(clients, 1u) << "the slow client was not dropped within 60 s";
  bool slow_dropped = false;
  int backlog = 0;
  const auto drain_until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (; !slow_dropped && std::chrono::steady_clock::now() < drain_until; ++backlog) slow_dropped = !slow.read(5);
  EXPECT_TRUE(slow_dropped) << backlog;
  std::cerr << "backlog " << backlog << "\n";
  EXPECT_NE(d.snapshot().dump(), "null");
  EXPECT_TRUE(watcher.read(5));
  EXPECT_EQ(d.stop(), 0);
  // The outputs kept the guarantee and their slew throughout (the recording's checker).
  EXPECT_EQ(recording::describe(recording::check_recording_file(d.record())), "");
}

TEST(WebConsole, SaveEditsTheFileInPlaceKeepsABackupAndReloads) {
  WebDaemon d(kWebPanel);
  ASSERT_NE(d.port(), 0) << d.log();
  ASSERT_TRUE(settled(d.wait_for(settled)));
  auto file = json::parse(http(d.port(), "GET", "/api/file").body);
  ASSERT_EQ(file["text"], kWebPanel);
  const std::string version = file["version"];
  const Headers post{{"Origin", d.origin()}, {"Content-Type", "application/json"}};

  // Invalid: the loader's own message, nothing written.
  json bad{{"version", version}, {"changes", json::array({{{"set", {"outputs", 0, "limits"}}, {"value", {2000, 1000}}}})}};
  auto r = http(d.port(), "POST", "/api/save", post, bad.dump());
  EXPECT_EQ(r.status, 422) << r.body;
  EXPECT_NE(r.body.find("limits"), std::string::npos) << r.body;
  EXPECT_EQ(slurp_file(d.panel()), kWebPanel);

  json ok{{"version", version},
          {"changes", json::array({{{"set", {"outputs", 0, "calibrate"}}, {"value", {{0, 1010}, {135, 1490}, {270, 1990}}}},
                                   {{"append", {"inputs"}}, {"entry", {{"from", "knobs/axis.Y"}, {"to", "sim/test/y[0]"}}}}})}};
  r = http(d.port(), "POST", "/api/save", post, ok.dump());
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(json::parse(r.body)["reloaded"], true);
  std::string expected = kWebPanel;
  const std::string old_cal = "calibrate: [[0, 1000], [270, 2000]]   # guessed";
  expected.replace(expected.find(old_cal), old_cal.size(), "calibrate: [[0, 1010], [135, 1490], [270, 1990]]   # guessed");
  const std::string after_input = "    calibrate: [[0, 0], [1024, 3000]]\n";
  expected.insert(expected.find(after_input) + after_input.size() - 1, "\n  - from: knobs/axis.Y\n    to: \"sim/test/y[0]\"");
  EXPECT_EQ(slurp_file(d.panel()), expected);
  EXPECT_EQ(slurp_file(d.panel() + ".bak"), kWebPanel);
  EXPECT_FALSE(std::filesystem::exists(d.panel() + ".tmp"));
  // The running panel is the new one: reloaded, the new calibration drives the servo.
  auto s = d.wait_for([](const json& s) { return s["reloads"] == 1 && s["outputs"][0]["device_value"] == 1490.0; });
  EXPECT_EQ(s["outputs"][0]["device_value"], 1490.0);
  EXPECT_EQ(s["inputs"].size(), 2u);
  EXPECT_NE(d.log().find("reloaded:"), std::string::npos);

  // A page that read the file before the save (the old version) does not overwrite it.
  r = http(d.port(), "POST", "/api/save", post, ok.dump());
  EXPECT_EQ(r.status, 409) << r.body;
  EXPECT_NE(r.body.find("changed on disk"), std::string::npos);
  // Nor does one that read it before an editor changed it.
  const std::string now_version = json::parse(http(d.port(), "GET", "/api/file").body)["version"];
  std::ofstream(d.panel(), std::ios::app) << "# edited by hand\n";
  json again{{"version", now_version}, {"changes", json::array({{{"set", {"outputs", 0, "slew"}}, {"value", 300}}})}};
  r = http(d.port(), "POST", "/api/save", post, again.dump());
  EXPECT_EQ(r.status, 409) << r.body;
  EXPECT_EQ(slurp_file(d.panel()), expected + "# edited by hand\n");
}

TEST(WebConsole, ReadOnlyConsoleChangesNothing) {
  std::string panel = kWebPanel;
  panel += "web: { read_only: true }\n";
  WebDaemon d(panel);
  ASSERT_NE(d.port(), 0) << d.log();
  const std::string version = json::parse(http(d.port(), "GET", "/api/file").body)["version"];
  json change{{"version", version}, {"changes", json::array({{{"set", {"outputs", 0, "slew"}}, {"value", 300}}})}};
  EXPECT_EQ(http(d.port(), "POST", "/api/save", {{"Origin", d.origin()}}, change.dump()).status, 403);
  WsClient ws;
  std::string err;
  ASSERT_TRUE(ws.connect(d.port(), "/ws", {{"Origin", d.origin()}}, &err)) << err;
  ws.send(R"({"op":"test","output":0,"value":1200})");
  bool refused = false;
  for (int i = 0; i < 50 && !refused; ++i) {
    auto m = ws.read(5);
    if (!m) break;
    auto j = json::parse(*m);
    refused = j["type"] == "reply" && j["ok"] == false && j["error"].get<std::string>().find("read-only") != std::string::npos;
  }
  EXPECT_TRUE(refused);
  EXPECT_EQ(d.snapshot()["outputs"][0]["testing"], false);
  EXPECT_EQ(slurp_file(d.panel()), panel);
}

}  // namespace
}  // namespace pb::test
