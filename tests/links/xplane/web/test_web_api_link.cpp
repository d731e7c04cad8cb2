// The Web API link (links/xplane/web/web_api_link) against the stand-in X-Plane Web API over
// real sockets on 127.0.0.1: looked up and subscribed on connect, a data dataref as text, a
// held command begun and ended, v1 (no commands), 403 ("Disable Incoming Traffic"), an unknown
// command, a dropped socket and an X-Plane restart (new ids: looked up again, nothing
// re-begun), and answers it never asked for.
#include "links/xplane/web/web_api_link.hpp"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include "fake_web_api.hpp"
#include "support/run_loop.hpp"

namespace pb::xplane::web {
namespace {

using namespace std::chrono_literals;
using testing::FakeDataref;
using testing::FakeWebApi;
using testing::FakeWebApiOptions;

constexpr const char* kIcao = "sim/aircraft/view/acf_ICAO";
constexpr const char* kStarter = "sim/starters/engage_starter_1";

testing::Bytes bytes(const std::string& s, std::size_t n) {
  testing::Bytes b(s.begin(), s.end());
  b.resize(n, 0);
  return b;
}

struct Recorder : WebApiListener {
  std::vector<std::pair<bool, std::string>> states;
  std::map<std::size_t, std::string> texts;
  int outages = 0;
  std::vector<std::string> problems;
  void on_link_state(bool connected, std::string_view why) override { states.emplace_back(connected, std::string(why)); }
  void on_text(std::size_t slot, std::string_view text) override { texts[slot] = std::string(text); }
  void on_outage() override { ++outages; }
  void on_problem(std::string_view what) override { problems.emplace_back(what); }
  bool said(const std::string& part) const {
    for (const auto& p : problems)
      if (p.find(part) != std::string::npos) return true;
    for (const auto& [c, w] : states)
      if (w.find(part) != std::string::npos) return true;
    return false;
  }
};

struct Rig {
  explicit Rig(FakeWebApiOptions o = {}) : fake(o) {
    fake.add_dataref(kIcao, FakeDataref{"data", bytes("C172", 40), false});
    fake.add_command(kStarter, "Engage starter #1");
    link = std::make_unique<WebApiLink>(io, WebApiConfig{"127.0.0.1", fake.port()},
                                        config::Reconnect{std::chrono::milliseconds(20), std::chrono::milliseconds(100)}, rec);
    link->set_datarefs({kIcao});
    link->set_commands({kStarter});
  }
  bool until(const std::function<bool()>& done) { return test::run_loop_until(io, done, 15s, 2ms); }
  // The link started and connected.
  bool connected() {
    link->start();
    return until([&] { return link->connected(); });
  }
  // The starter begun by the link and active at X-Plane.
  bool holding_the_starter() {
    return link->begin_command(kStarter, nullptr) && until([&] { return fake.command_active(kStarter); });
  }
  boost::asio::io_context io;
  FakeWebApi fake;
  Recorder rec;
  std::unique_ptr<WebApiLink> link;
};

TEST(WebApiLink, ConnectsLooksUpSubscribesAndBringsADataDatarefAsText) {
  Rig r;
  r.link->start();
  ASSERT_TRUE(r.until([&] { return r.rec.texts.count(0); })) << r.link->state_text();
  EXPECT_EQ(r.rec.texts[0], "C172");
  EXPECT_TRUE(r.link->connected());
  EXPECT_EQ(r.link->version(), 3);
  EXPECT_EQ(r.link->state_text(), "connected to 127.0.0.1:" + std::to_string(r.fake.port()) + " (X-Plane 12.4.0, API v3)");
  r.fake.set_value(kIcao, bytes("SR22", 40));
  ASSERT_TRUE(r.until([&] { return r.rec.texts[0] == "SR22"; }));
}

TEST(WebApiLink, AHeldCommandIsActiveFromBeginToEnd) {
  Rig r;
  ASSERT_TRUE(r.connected());
  std::string why;
  ASSERT_TRUE(r.link->begin_command(kStarter, &why)) << why;
  ASSERT_TRUE(r.until([&] { return r.fake.command_active(kStarter); }));
  r.link->end_command(kStarter);
  ASSERT_TRUE(r.until([&] { return !r.fake.command_active(kStarter); }));
  const auto changes = r.fake.command_changes();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_TRUE(changes[0].is_active);
  EXPECT_FALSE(changes[0].duration.has_value()) << "held: no duration";
  EXPECT_FALSE(changes[1].is_active);
}

TEST(WebApiLink, StopEndsAHeldCommand) {
  Rig r;
  ASSERT_TRUE(r.connected());
  ASSERT_TRUE(r.holding_the_starter());
  r.link->stop();
  EXPECT_TRUE(test::run_loop_until(r.io, [&] { return !r.fake.command_active(kStarter); }, 15s, 2ms));
}

// A lost socket releases every held command at X-Plane; the link connects again and begins
// nothing by itself (a starter must not crank); the key pressed again holds it again.
TEST(WebApiLink, ADroppedSocketReleasesTheCommandAndNothingIsBegunAgain) {
  Rig r;
  ASSERT_TRUE(r.connected());
  ASSERT_TRUE(r.holding_the_starter());
  r.fake.drop_connections();
  ASSERT_TRUE(r.until([&] { return r.rec.outages == 1; }));
  ASSERT_TRUE(r.until([&] { return r.link->connected(); })) << "connected again";
  EXPECT_FALSE(r.fake.command_active(kStarter));
  r.link->end_command(kStarter);  // the key released later: nothing to end on this connection
  const auto changes = r.fake.command_changes();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[1].cause, testing::CommandCause::disconnect);
  ASSERT_TRUE(r.link->begin_command(kStarter, nullptr));
  EXPECT_TRUE(r.until([&] { return r.fake.command_active(kStarter); }));
}

TEST(WebApiLink, AnXPlaneRestartWithNewIdsIsLookedUpAgain) {
  Rig r;
  r.link->start();
  ASSERT_TRUE(r.until([&] { return r.rec.texts[0] == "C172"; }));
  const auto old_id = r.fake.command_id(kStarter);
  r.fake.restart();
  ASSERT_NE(r.fake.command_id(kStarter), old_id);
  r.fake.set_value(kIcao, bytes("B738", 40));
  ASSERT_TRUE(r.until([&] { return r.link->connected() && r.rec.texts[0] == "B738"; }));
  ASSERT_TRUE(r.link->begin_command(kStarter, nullptr));
  EXPECT_TRUE(r.until([&] { return r.fake.command_active(kStarter); })) << "the new id";
}

TEST(WebApiLink, VersionOneCannotHoldCommandsAndSaysSo) {
  Rig r(FakeWebApiOptions{.api_versions = {"v1"}});
  r.link->start();
  ASSERT_TRUE(r.until([&] { return r.rec.texts.count(0); }));
  EXPECT_EQ(r.link->version(), 1);
  std::string why;
  EXPECT_FALSE(r.link->begin_command(kStarter, &why));
  EXPECT_EQ(why, "X-Plane's Web API v1 (X-Plane 12.1.1-12.1.3) cannot hold commands: 12.1.4 or newer can");
}

TEST(WebApiLink, ForbiddenNamesXPlanesSetting) {
  Rig r(FakeWebApiOptions{.forbidden = true});
  r.link->start();
  ASSERT_TRUE(r.until([&] { return !r.rec.states.empty(); }));
  EXPECT_FALSE(r.rec.states.front().first);
  EXPECT_NE(r.rec.states.front().second.find("turn off \"Disable Incoming Traffic\" in X-Plane's Settings, Network"),
            std::string::npos)
      << r.rec.states.front().second;
  // Said once per streak, not at every retry.
  r.until([&] { return r.link->counters().requests >= 5; });
  EXPECT_EQ(r.rec.states.size(), 1u);
  r.fake.set_forbidden(false);
  EXPECT_TRUE(r.until([&] { return r.link->connected(); }));
}

TEST(WebApiLink, AnUnknownCommandIsSaidAndCannotBeBegun) {
  Rig r;
  r.link->set_commands({kStarter, "sim/no/such_command"});
  ASSERT_TRUE(r.connected());
  EXPECT_TRUE(r.rec.said("X-Plane has no command sim/no/such_command"));
  std::string why;
  EXPECT_FALSE(r.link->begin_command("sim/no/such_command", &why));
  EXPECT_EQ(why, "X-Plane has no command sim/no/such_command");
}

TEST(WebApiLink, AnAnswerToNothingAskedAndAMalformedMessageAreCountedAndSaid) {
  Rig r;
  ASSERT_TRUE(r.connected());
  r.fake.send_raw(R"({"type":"result","req_id":987654,"success":true})");
  r.fake.send_raw("not json");
  ASSERT_TRUE(r.until([&] { return r.link->counters().unknown_req_ids == 1 && r.link->counters().malformed == 1; }));
  EXPECT_TRUE(r.rec.said("never sent (req_id 987654)"));
  EXPECT_TRUE(r.link->connected()) << "the link goes on";
}

TEST(WebApiUrl, ParsedOrRefusedWithWhatToWrite) {
  std::string why;
  auto c = parse_web_url("http://192.168.1.20:8086", &why);
  ASSERT_TRUE(c) << why;
  EXPECT_EQ(c->host, "192.168.1.20");
  EXPECT_EQ(c->port, 8086);
  EXPECT_EQ(parse_web_url("http://localhost", &why)->port, 8086);
  EXPECT_FALSE(parse_web_url("https://127.0.0.1:8086", &why));
  EXPECT_EQ(why, "'https://127.0.0.1:8086': X-Plane serves its Web API over plain http:// (expected http://HOST:PORT, e.g. "
                 "http://127.0.0.1:8086)");
  EXPECT_FALSE(parse_web_url("http://127.0.0.1:8086/api/v2", &why));
  EXPECT_FALSE(parse_web_url("http://127.0.0.1:0", &why));
  EXPECT_TRUE(is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(is_loopback_host("localhost"));
  EXPECT_FALSE(is_loopback_host("192.168.1.20"));
}

}  // namespace
}  // namespace pb::xplane::web
