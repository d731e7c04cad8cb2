// The fake X-Plane Web API against a small Beast HTTP client and a Beast WebSocket client, over
// real sockets on 127.0.0.1: what a Web API client will meet (versions, lookups, updates, held
// commands, restarts, 403, broken answers) is what ../shared/xplane-webapi specifies.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <nlohmann/json.hpp>
#include <thread>

#include "beast_names.hpp"
#include "fake_web_api.hpp"
#include "support/wait_until.hpp"

namespace pb::xplane::web::testing {
namespace {

using namespace std::chrono_literals;

constexpr auto kTimeout = 10s;  // generous: every wait ends as soon as its condition holds

template <class Pred>
bool eventually(Pred done, Clock::duration timeout = kTimeout) {
  return pb::test::wait_until(done, timeout, 2ms);
}

// --- a synchronous HTTP client: one request per connection --------------------------------

struct Reply {
  int status = 0;  // 0: no answer in time
  std::string content_type, body;
  json parsed() const { return json::parse(body, nullptr, false); }
};

Reply request(std::uint16_t port, http::verb verb, const std::string& target, const std::string& body = {}) {
  asio::io_context io;
  tcp::socket socket(io);
  beast::flat_buffer buffer;
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, "localhost:" + std::to_string(port));
  req.set(http::field::accept, "application/json");
  if (!body.empty()) req.set(http::field::content_type, "application/json");
  req.body() = body;
  req.prepare_payload();
  http::response<http::string_body> res;
  bool done = false;
  socket.async_connect({asio::ip::address_v4::loopback(), port}, [&](const beast::error_code& ec) {
    if (ec) return;
    http::async_write(socket, req, [&](const beast::error_code& ec, std::size_t) {
      if (ec) return;
      http::async_read(socket, buffer, res, [&](const beast::error_code& ec, std::size_t) { done = !ec; });
    });
  });
  io.run_for(kTimeout);
  if (!done) {
    beast::error_code ignored;
    socket.close(ignored);  // the pending handlers run (aborted) before what they refer to goes
    io.restart();
    io.run();
    return {};
  }
  return {static_cast<int>(res.result_int()), std::string(res[http::field::content_type]), res.body()};
}

Reply get(std::uint16_t port, const std::string& target) { return request(port, http::verb::get, target); }

// --- a WebSocket client: reads all the time into a mailbox, takes what a test waits for ----

struct Frame {
  std::string text;
  bool binary = false;
  json parsed() const { return json::parse(text, nullptr, false); }
};

// One connection per client object.
class WsClient {
 public:
  WsClient() = default;
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;
  ~WsClient() { abort(); }

  // The handshake's HTTP status: 101 when open, 403 or 404 when refused, 0 when no answer.
  int connect(std::uint16_t port, const std::string& path = "/api/v3") {
    int status = 0;
    ws_.next_layer().async_connect({asio::ip::address_v4::loopback(), port}, [&](const beast::error_code& ec) {
      if (ec) return;
      ws_.async_handshake(res_, "localhost:" + std::to_string(port), path, [&](const beast::error_code& ec) {
        status = static_cast<int>(res_.result_int());
        open_ = !ec;
        if (open_) read();
      });
    });
    run_until([&] { return status != 0; }, kTimeout);
    return status;
  }

  bool send_text(const std::string& text) {
    bool done = false, ok = false;
    ws_.text(true);
    ws_.async_write(asio::buffer(text), [&](const beast::error_code& ec, std::size_t) {
      done = true;
      ok = !ec;
    });
    run_until([&] { return done; }, kTimeout);
    return ok;
  }

  // Sends a request and returns its result (null if none came in time); other messages stay.
  json call(const std::string& type, json params) {
    const std::int64_t id = next_req_id_++;
    if (!send_text(json{{"req_id", id}, {"type", type}, {"params", std::move(params)}}.dump())) return nullptr;
    auto f = take([&](const json& m) { return m.value("type", "") == "result" && m.value("req_id", -1) == id; });
    return f ? f->parsed() : json();
  }

  // The first message `pred` accepts (those before it stay in the mailbox), or none in time.
  template <class Pred>
  std::optional<Frame> take(Pred pred, Clock::duration timeout = kTimeout) {
    std::optional<Frame> found;
    run_until([&] {
      for (auto it = inbox_.begin(); it != inbox_.end(); ++it) {
        const json m = it->parsed();
        if (!m.is_discarded() && pred(m)) {
          found = std::move(*it);
          inbox_.erase(it);
          return true;
        }
      }
      return false;
    }, timeout);
    return found;
  }
  std::optional<Frame> next(Clock::duration timeout = kTimeout) {
    run_until([&] { return !inbox_.empty(); }, timeout);
    if (inbox_.empty()) return std::nullopt;
    Frame f = std::move(inbox_.front());
    inbox_.pop_front();
    return f;
  }
  // The next dataref_update_values carrying `id`: its data.
  json update_with(std::int64_t id) {
    auto f = take([&](const json& m) { return is_update(m) && m["data"].contains(std::to_string(id)); });
    return f ? f->parsed()["data"] : json();
  }
  // Whether a message already received (and not taken) is an update carrying `id`.
  bool holds_update_with(std::int64_t id) const {
    return std::any_of(inbox_.begin(), inbox_.end(), [&](const Frame& f) {
      const json m = f.parsed();
      return !m.is_discarded() && is_update(m) && m["data"].contains(std::to_string(id));
    });
  }

  bool open() const { return open_; }
  bool wait_closed() {
    run_until([&] { return !open_; }, kTimeout);
    return !open_;
  }
  // A clean close (close frames both ways).
  void close() {
    if (!open_) return;
    ws_.async_close(websocket::close_code::normal, [](const beast::error_code&) {});
    wait_closed();
  }
  // The TCP connection ends without a close frame (a crash, a pulled cable).
  void abort() {
    beast::error_code ignored;
    ws_.next_layer().close(ignored);
    io_.restart();
    io_.run();  // the pending read ends (aborted) while this object still exists
    open_ = false;
  }

 private:
  static bool is_update(const json& m) { return m.value("type", "") == "dataref_update_values" && m.contains("data"); }

  void read() {
    ws_.async_read(buffer_, [this](const beast::error_code& ec, std::size_t) {
      if (ec) {
        open_ = false;
        return;
      }
      inbox_.push_back({beast::buffers_to_string(buffer_.data()), ws_.got_binary()});
      buffer_.consume(buffer_.size());
      read();
    });
  }

  template <class Pred>
  void run_until(Pred done, Clock::duration timeout) {
    const auto end = Clock::now() + timeout;
    while (!done() && Clock::now() < end) {
      io_.restart();
      if (io_.run_one_for(end - Clock::now()) == 0 && io_.stopped()) return;  // nothing left to wait for
    }
  }

  asio::io_context io_;
  websocket::stream<tcp::socket> ws_{io_};
  websocket::response_type res_;
  beast::flat_buffer buffer_;
  std::deque<Frame> inbox_;
  bool open_ = false;
  std::int64_t next_req_id_ = 1;
};

// --- the sim's tables ----------------------------------------------------------------------

constexpr const char* kAirspeed = "sim/cockpit2/gauges/indicators/airspeed_kts_pilot";
constexpr const char* kBattery = "sim/cockpit/electrical/battery_on";
constexpr const char* kN1 = "sim/flightmodel/engine/ENGN_N1_";
constexpr const char* kTailnum = "sim/aircraft/view/acf_tailnum";
constexpr const char* kZulu = "sim/time/zulu_time_sec";
constexpr const char* kBrightness = "sim/cockpit2/switches/panel_brightness_ratio";
constexpr const char* kStarter = "sim/starters/engage_starter_1";
constexpr const char* kLanding = "sim/lights/landing_lights_toggle";

FakeWebApiOptions quick(std::vector<std::string> versions = {"v1", "v2", "v3"}) {
  FakeWebApiOptions o;
  o.api_versions = std::move(versions);
  o.update_period = 0.02;  // tests wait less; the behaviour is X-Plane's 10 Hz one
  return o;
}

void fill(FakeWebApi& fake) {
  fake.add_dataref(kAirspeed, {"float", 120.5, false});
  fake.add_dataref(kBattery, {"int", 1.0, true});
  fake.add_dataref(kN1, {"float_array", std::vector<double>{10, 20, 30, 40}, true});
  fake.add_dataref(kTailnum, {"data", Bytes{'N', '1', '7', '2'}, false});
  fake.add_dataref(kZulu, {"double", 43200.0, true});
  fake.add_dataref(kBrightness, {"int_array", std::vector<double>{1, 0, 1}, true});
  fake.add_command(kStarter, "Engage starter #1.");
  fake.add_command(kLanding, "Landing lights toggle.");
}

// What most tests begin with: the filled fake, and a client on its WebSocket.
struct Session {
  FakeWebApi fake{quick()};
  WsClient ws;
  ::testing::AssertionResult connected() {
    fill(fake);
    if (const int status = ws.connect(fake.port()); status != 101)
      return ::testing::AssertionFailure() << "the upgrade answered " << status;
    return ::testing::AssertionSuccess();
  }
};

std::int64_t id(const FakeWebApi& fake, const char* name) {
  auto i = fake.dataref_id(name);
  return i ? *i : fake.command_id(name).value_or(0);
}
std::string key(const FakeWebApi& fake, const char* name) { return std::to_string(id(fake, name)); }

json refs(std::initializer_list<json> items) { return {{"datarefs", json(items)}}; }
json cmds(std::initializer_list<json> items) { return {{"commands", json(items)}}; }

void expect_error(const json& result, const std::string& code) {
  ASSERT_TRUE(result.is_object()) << "no result";
  EXPECT_EQ(result.value("success", true), false) << result;
  EXPECT_EQ(result.value("error_code", ""), code) << result;
}
void expect_success(const json& result) {
  ASSERT_TRUE(result.is_object()) << "no result";
  EXPECT_EQ(result.value("success", false), true) << result;
}

// --- versions ------------------------------------------------------------------------------

TEST(FakeWebApi, CapabilitiesListTheOfferedVersionsAndTheSimsVersion) {
  FakeWebApi v3(quick());
  const Reply r = get(v3.port(), "/api/capabilities");
  ASSERT_EQ(r.status, 200);
  EXPECT_NE(r.content_type.find("application/json"), std::string::npos);
  EXPECT_EQ(r.parsed(), json::parse(R"({"api":{"versions":["v1","v2","v3"]},"x-plane":{"version":"12.4.0"}})"));

  FakeWebApiOptions o = quick({"v1", "v2"});
  o.xplane_version = "12.1.4";
  FakeWebApi v2(o);
  EXPECT_EQ(get(v2.port(), "/api/capabilities").parsed(),
            json::parse(R"({"api":{"versions":["v1","v2"]},"x-plane":{"version":"12.1.4"}})"));
  EXPECT_EQ(get(v2.port(), "/api/v2/datarefs").status, 200);
  EXPECT_EQ(get(v2.port(), "/api/v3/datarefs").status, 404);  // not offered
  WsClient refused, ws;
  EXPECT_EQ(refused.connect(v2.port(), "/api/v3"), 404);
  EXPECT_EQ(ws.connect(v2.port(), "/api/v2"), 101);
}

TEST(FakeWebApi, V1HasNoCapabilitiesAndNoCommands) {
  FakeWebApiOptions o = quick({"v1"});
  o.xplane_version = "12.1.3";
  FakeWebApi fake(o);
  fill(fake);
  // Drogon's HTML 404, not JSON: the client learns "v1" from it.
  const Reply caps = get(fake.port(), "/api/capabilities");
  EXPECT_EQ(caps.status, 404);
  EXPECT_NE(caps.content_type.find("text/html"), std::string::npos);
  EXPECT_EQ(get(fake.port(), "/api/v1/commands?filter[name]=" + std::string(kStarter)).status, 404);
  EXPECT_EQ(get(fake.port(), "/api/v2/datarefs").status, 404);
  EXPECT_EQ(get(fake.port(), "/api/v1/datarefs?filter[name]=" + std::string(kBattery)).status, 200);

  WsClient ws;
  ASSERT_EQ(ws.connect(fake.port(), "/api/v1"), 101);
  const json sub = ws.call("command_subscribe_is_active", cmds({{{"id", id(fake, kStarter)}}}));
  expect_error(sub, "unknown_type");
  expect_error(ws.call("command_set_is_active", cmds({{{"id", id(fake, kStarter)}, {"is_active", true}}})),
               "unknown_type");
  EXPECT_FALSE(fake.command_active(kStarter));
  expect_success(ws.call("dataref_subscribe_values", refs({{{"id", id(fake, kBattery)}}})));
  EXPECT_EQ(ws.update_with(id(fake, kBattery))[key(fake, kBattery)], 1);
}

// --- lookups and REST reads ----------------------------------------------------------------

TEST(FakeWebApi, LooksUpDatarefsByExactNameOrAnswers404) {
  FakeWebApi fake(quick());
  fill(fake);
  // One name plain, one percent-encoded (brackets and slashes), as clients send them.
  const Reply r = get(fake.port(), "/api/v3/datarefs?filter[name]=" + std::string(kAirspeed) +
                                       "&filter%5Bname%5D=sim%2Ftime%2Fzulu_time_sec");
  ASSERT_EQ(r.status, 200) << r.body;
  const json data = r.parsed()["data"];
  ASSERT_EQ(data.size(), 2u) << r.body;
  EXPECT_EQ(data[0], (json{{"id", id(fake, kAirspeed)}, {"name", kAirspeed}, {"value_type", "float"},
                           {"is_writable", false}}));
  EXPECT_EQ(data[1], (json{{"id", id(fake, kZulu)}, {"name", kZulu}, {"value_type", "double"}, {"is_writable", true}}));
  EXPECT_GT(data[0]["id"].get<std::int64_t>(), std::int64_t{1} << 32);  // X-Plane's ids do not fit 32 bits

  const Reply missing = get(fake.port(), "/api/v3/datarefs?filter[name]=" + std::string(kAirspeed) +
                                             "&filter[name]=sim/time");  // a prefix is not a name
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(missing.parsed()["error_code"], "invalid_dataref_name");
  EXPECT_EQ(missing.parsed()["error_message"], "Dataref name 'sim/time' doesn't exist");
  EXPECT_EQ(get(fake.port(), "/api/v3/datarefs").parsed()["data"].size(), 6u);  // no filter: all
  EXPECT_EQ(get(fake.port(), "/api/v3/datarefs/count").parsed()["data"], 6);
}

TEST(FakeWebApi, LooksUpCommandsByExactNameOrAnswers404) {
  FakeWebApi fake(quick());
  fill(fake);
  const Reply r = get(fake.port(), "/api/v2/commands?filter[name]=" + std::string(kStarter));
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.parsed()["data"],
            json::array({{{"id", id(fake, kStarter)}, {"name", kStarter}, {"description", "Engage starter #1."}}}));
  const Reply missing = get(fake.port(), "/api/v2/commands?filter[name]=sim/none");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(missing.parsed()["error_code"], "invalid_command_name");
  EXPECT_NE(id(fake, kStarter), id(fake, kLanding));
}

TEST(FakeWebApi, ReadsValuesOverRestWithTheSpecsErrors) {
  FakeWebApi fake(quick());
  fill(fake);
  auto value = [&](const char* name, const std::string& query = {}) {
    return get(fake.port(), "/api/v3/datarefs/" + key(fake, name) + "/value" + query);
  };
  EXPECT_EQ(value(kAirspeed).parsed(), json::parse(R"({"data":120.5})"));
  EXPECT_EQ(value(kBattery).body, R"({"data":1})");  // an int is a JSON integer
  EXPECT_EQ(value(kN1).parsed()["data"], json::array({10.0, 20.0, 30.0, 40.0}));
  EXPECT_EQ(value(kN1, "?index=2").parsed()["data"], 30.0);
  EXPECT_EQ(value(kTailnum).parsed()["data"], "TjE3Mg==");  // "N172", base64
  const Reply scalar_index = value(kAirspeed, "?index=0");
  EXPECT_EQ(scalar_index.status, 400);
  EXPECT_EQ(scalar_index.parsed()["error_code"], "not_an_array");
  const Reply past_end = value(kN1, "?index=4");
  EXPECT_EQ(past_end.status, 400);
  EXPECT_EQ(past_end.parsed()["error_code"], "index_out_of_range");
  const Reply unknown = get(fake.port(), "/api/v3/datarefs/99999/value");
  EXPECT_EQ(unknown.status, 404);
  EXPECT_EQ(unknown.parsed(), json::parse(R"({"error_code":"invalid_dataref_id",
                                              "error_message":"Dataref id 99999 doesn't exist"})"));
  EXPECT_EQ(get(fake.port(), "/api/v3/flight").status, 404);  // not served by the fake
}

TEST(FakeWebApi, RestWritesAndActivationsFollowTheSpec) {
  FakeWebApi fake(quick());
  fill(fake);
  const auto base = "/api/v3/datarefs/";
  const Reply ok = request(fake.port(), http::verb::patch, base + key(fake, kZulu) + "/value", R"({"data":100.5})");
  EXPECT_EQ(ok.status, 200);
  EXPECT_EQ(ok.body, "null");
  EXPECT_EQ(std::get<double>(fake.value(kZulu)), 100.5);
  const Reply element =
      request(fake.port(), http::verb::patch, base + key(fake, kN1) + "/value?index=1", R"({"data":25})");
  EXPECT_EQ(element.status, 200);
  EXPECT_EQ(std::get<std::vector<double>>(fake.value(kN1)), (std::vector<double>{10, 25, 30, 40}));
  const Reply ro = request(fake.port(), http::verb::patch, base + key(fake, kAirspeed) + "/value", R"({"data":1})");
  EXPECT_EQ(ro.status, 403);
  EXPECT_EQ(ro.parsed()["error_code"], "dataref_is_readonly");
  const Reply short_array =
      request(fake.port(), http::verb::patch, base + key(fake, kN1) + "/value", R"({"data":[1,2]})");
  EXPECT_EQ(short_array.status, 400);
  EXPECT_EQ(short_array.parsed()["error_code"], "incompatible_data");

  const auto activate = "/api/v2/command/" + key(fake, kLanding) + "/activate";
  EXPECT_EQ(request(fake.port(), http::verb::post, activate, R"({"duration":11})").parsed()["error_code"],
            "duration_out_of_range");
  EXPECT_EQ(request(fake.port(), http::verb::post, activate, R"({})").parsed()["error_code"], "duration_missing");
  EXPECT_EQ(request(fake.port(), http::verb::post, activate, R"({"duration":0.1})").status, 200);
  EXPECT_TRUE(fake.command_active(kLanding));
  EXPECT_TRUE(eventually([&] { return !fake.command_active(kLanding); }));
  const auto changes = fake.command_changes();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].client, 0u);
  EXPECT_EQ(changes[1].cause, CommandCause::duration_elapsed);
}

// --- dataref subscriptions -----------------------------------------------------------------

TEST(FakeWebApi, SubscribedValuesArriveWholeThenOnlyWhatChanged) {
  Session session;
  ASSERT_TRUE(session.connected());
  auto& [fake, ws] = session;
  const json result = ws.call("dataref_subscribe_values", refs({{{"id", id(fake, kAirspeed)}},
                                                                {{"id", id(fake, kBattery)}},
                                                                {{"id", id(fake, kN1)}, {"index", 2}},
                                                                {{"id", id(fake, kBrightness)}, {"index", {0, 2}}},
                                                                {{"id", id(fake, kTailnum)}}}));
  expect_success(result);
  EXPECT_EQ(result["req_id"], 1);
  const json first = ws.update_with(id(fake, kAirspeed));
  EXPECT_EQ(first, (json{{key(fake, kAirspeed), 120.5},
                         {key(fake, kBattery), 1},
                         {key(fake, kN1), 30.0},  // one index: the element alone
                         {key(fake, kBrightness), {1, 1}},
                         {key(fake, kTailnum), "TjE3Mg=="}}));

  fake.set_value(kAirspeed, 121.0);
  EXPECT_EQ(ws.update_with(id(fake, kAirspeed)), (json{{key(fake, kAirspeed), 121.0}}));

  // Element 0 of N1 is not subscribed: its change sends nothing. The brightness change made
  // after it is the proof: had N1 been sent, it would have come in that update or before.
  fake.set_value(kN1, std::vector<double>{11, 20, 30, 40});
  fake.set_value(kBrightness, std::vector<double>{1, 0, 0});
  EXPECT_EQ(ws.update_with(id(fake, kBrightness)), (json{{key(fake, kBrightness), {1, 0}}}));
  EXPECT_FALSE(ws.holds_update_with(id(fake, kN1)));
  fake.set_value(kTailnum, Bytes{'N', '7', '3', '7'});
  EXPECT_EQ(ws.update_with(id(fake, kTailnum)), (json{{key(fake, kTailnum), "TjczNw=="}}));  // "N737"
  EXPECT_EQ(fake.dataref_subscribers(kAirspeed), 1u);
}

TEST(FakeWebApi, UpdatesComeAtMostOncePerPeriodWithTheLatestValue) {
  FakeWebApi fake;  // the default period: 0.1 s, as X-Plane's ~10 Hz
  fill(fake);
  WsClient ws;
  ASSERT_EQ(ws.connect(fake.port()), 101);
  expect_success(ws.call("dataref_subscribe_values", refs({{{"id", id(fake, kZulu)}}})));
  ASSERT_TRUE(ws.update_with(id(fake, kZulu)).is_object());
  // The sim changes it 100 times, every 5 ms or so: at most one update per period goes out
  // (counted against the time it really took, however slow the machine), the last one
  // carrying the last value.
  const auto start = Clock::now();
  constexpr double kLast = 100;
  for (double v = 1; v <= kLast; ++v) {
    fake.set_value(kZulu, v);
    std::this_thread::sleep_for(5ms);
  }
  int updates = 0;
  json latest = json::object();
  while (latest.value(key(fake, kZulu), -1.0) != kLast) {
    latest = ws.update_with(id(fake, kZulu));
    ASSERT_TRUE(latest.is_object()) << "the last value never came";
    ++updates;
  }
  const double periods = std::chrono::duration<double>(Clock::now() - start).count() / 0.1;
  EXPECT_LE(updates, periods + 2) << "one update per period, one period of slack each side";
  EXPECT_LT(updates, 50) << "far fewer updates than changes";
}

TEST(FakeWebApi, RefusedSubscriptionsNameTheProblemAndSubscribeNothing) {
  Session session;
  ASSERT_TRUE(session.connected());
  auto& [fake, ws] = session;
  // One good id and one unknown: refused whole.
  const json mixed = ws.call("dataref_subscribe_values", refs({{{"id", id(fake, kAirspeed)}}, {{"id", 99999}}}));
  expect_error(mixed, "invalid_dataref_id");
  EXPECT_EQ(mixed["error_message"], "Dataref id 99999 doesn't exist");
  EXPECT_EQ(mixed["req_id"], 1);
  EXPECT_EQ(fake.dataref_subscribers(kAirspeed), 0u);
  expect_error(ws.call("dataref_subscribe_values", refs({{{"id", id(fake, kAirspeed)}, {"index", 0}}})),
               "not_an_array");
  expect_error(ws.call("dataref_subscribe_values", refs({{{"id", id(fake, kN1)}, {"index", {1, 4}}}})),
               "index_out_of_range");
  const json unknown = ws.call("dataref_subscribe_value", refs({}));
  expect_error(unknown, "unknown_type");
  EXPECT_EQ(unknown["req_id"], 4);
  EXPECT_TRUE(ws.send_text("{\"type\":\"dataref_subscribe_values\",\"params\":{\"datarefs\":[]}}"));  // no req_id
  auto no_id = ws.next();
  ASSERT_TRUE(no_id);
  expect_error(no_id->parsed(), "invalid_request");
  EXPECT_EQ(fake.dataref_subscribers(kN1), 0u);
}

TEST(FakeWebApi, UnsubscribedValuesStopArriving) {
  Session session;
  ASSERT_TRUE(session.connected());
  auto& [fake, ws] = session;
  expect_success(ws.call("dataref_subscribe_values", refs({{{"id", id(fake, kZulu)}}, {{"id", id(fake, kBattery)}}})));
  ASSERT_TRUE(ws.update_with(id(fake, kZulu)).is_object());
  expect_success(ws.call("dataref_unsubscribe_values", refs({{{"id", id(fake, kZulu)}}})));
  expect_success(ws.call("dataref_unsubscribe_values", refs({{{"id", id(fake, kZulu)}}})));  // idempotent
  fake.set_value(kZulu, 1.0);
  fake.set_value(kBattery, 0.0);
  EXPECT_EQ(ws.update_with(id(fake, kBattery)), (json{{key(fake, kBattery), 0}}));
  EXPECT_FALSE(ws.holds_update_with(id(fake, kZulu)));
  const json all = ws.call("dataref_unsubscribe_values", {{"datarefs", "all"}});
  expect_success(all);
  EXPECT_EQ(fake.dataref_subscribers(kBattery), 0u);
}

TEST(FakeWebApi, PausedUpdatesSendNothingUntilResumed) {
  Session session;
  ASSERT_TRUE(session.connected());
  auto& [fake, ws] = session;
  expect_success(ws.call("dataref_subscribe_values", refs({{{"id", id(fake, kZulu)}}})));
  ASSERT_TRUE(ws.update_with(id(fake, kZulu)).is_object());
  fake.pause_updates(true);
  fake.set_value(kZulu, 5.0);
  // Ten update periods of silence: nothing may come while paused.
  EXPECT_FALSE(ws.next(200ms)) << "an update while paused";
  fake.pause_updates(false);
  EXPECT_EQ(ws.update_with(id(fake, kZulu)), (json{{key(fake, kZulu), 5.0}}));
}

TEST(FakeWebApi, ClientWritesReachTheSimAndRefusedOnesWriteNothing) {
  Session session;
  ASSERT_TRUE(session.connected());
  auto& [fake, ws] = session;
  expect_success(ws.call("dataref_set_values", refs({{{"id", id(fake, kZulu)}, {"value", 100.25}},
                                                     {{"id", id(fake, kN1)}, {"value", {1, 2, 3, 4}}},
                                                     {{"id", id(fake, kBrightness)}, {"value", 1.7}, {"index", 1}}})));
  EXPECT_EQ(std::get<double>(fake.value(kZulu)), 100.25);
  EXPECT_EQ(std::get<std::vector<double>>(fake.value(kN1)), (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(std::get<std::vector<double>>(fake.value(kBrightness)), (std::vector<double>{1, 1, 1}));  // an int
  expect_error(ws.call("dataref_set_values", refs({{{"id", id(fake, kZulu)}, {"value", 7.0}},
                                                   {{"id", id(fake, kN1)}, {"value", {1, 2, 3}}}})),
               "insufficient_data");
  EXPECT_EQ(std::get<double>(fake.value(kZulu)), 100.25);  // the refused request wrote nothing
  expect_error(ws.call("dataref_set_values", refs({{{"id", id(fake, kAirspeed)}, {"value", 1.0}}})),
               "dataref_is_readonly");
  expect_error(ws.call("dataref_set_values", refs({{{"id", id(fake, kZulu)}, {"value", 1.0}, {"index", 0}}})),
               "not_an_array");
}

// --- commands ------------------------------------------------------------------------------

TEST(FakeWebApi, AHeldCommandStaysActiveUntilReleased) {
  Session session;
  ASSERT_TRUE(session.connected());
  auto& [fake, ws] = session;
  const auto starter = id(fake, kStarter);
  expect_success(ws.call("command_subscribe_is_active", cmds({{{"id", starter}}})));
  expect_success(ws.call("command_set_is_active", cmds({{{"id", starter}, {"is_active", true}}})));
  auto on = ws.take([](const json& m) { return m.value("type", "") == "command_update_is_active"; });
  ASSERT_TRUE(on);
  EXPECT_EQ(on->parsed()["data"], (json{{key(fake, kStarter), true}}));
  EXPECT_TRUE(fake.command_active(kStarter));
  EXPECT_EQ(fake.command_holders(kStarter), 1u);
  // Held with no duration: nothing ends it while time passes (fifteen update periods).
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(fake.command_active(kStarter));

  expect_success(ws.call("command_set_is_active", cmds({{{"id", starter}, {"is_active", false}}})));
  auto off = ws.take([](const json& m) { return m.value("type", "") == "command_update_is_active"; });
  ASSERT_TRUE(off);
  EXPECT_EQ(off->parsed()["data"], (json{{key(fake, kStarter), false}}));
  EXPECT_FALSE(fake.command_active(kStarter));
  const auto changes = fake.command_changes();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].name, kStarter);
  EXPECT_TRUE(changes[0].is_active);
  EXPECT_FALSE(changes[0].duration);
  EXPECT_FALSE(changes[1].is_active);
  EXPECT_EQ(changes[1].cause, CommandCause::request);
  EXPECT_EQ(changes[0].client, changes[1].client);
  EXPECT_GE(changes[1].time - changes[0].time, 300ms);
}

TEST(FakeWebApi, EveryCommandAClientHoldsIsReleasedWhenItsWebSocketCloses) {
  FakeWebApi fake(quick());
  fill(fake);
  WsClient a, b;
  ASSERT_EQ(a.connect(fake.port()), 101);
  ASSERT_EQ(b.connect(fake.port()), 101);
  expect_success(b.call("command_subscribe_is_active", cmds({{{"id", id(fake, kStarter)}}})));
  expect_success(a.call("command_set_is_active", cmds({{{"id", id(fake, kStarter)}, {"is_active", true}},
                                                       {{"id", id(fake, kLanding)}, {"is_active", true}}})));
  expect_success(b.call("command_set_is_active", cmds({{{"id", id(fake, kLanding)}, {"is_active", true}}})));
  EXPECT_EQ(fake.command_holders(kLanding), 2u);

  a.abort();  // no close frame: the TCP connection just ends
  ASSERT_TRUE(eventually([&] { return !fake.command_active(kStarter); }));
  EXPECT_TRUE(fake.command_active(kLanding));  // b still holds it
  EXPECT_EQ(fake.command_holders(kLanding), 1u);
  auto off = b.take([&](const json& m) {
    return m.value("type", "") == "command_update_is_active" && m["data"].value(key(fake, kStarter), true) == false;
  });
  EXPECT_TRUE(off) << "b, subscribed, hears the starter end";
  const auto changes = fake.command_changes();
  const auto starter_end = std::find_if(changes.begin(), changes.end(),
                                        [](const CommandChange& c) { return c.name == kStarter && !c.is_active; });
  ASSERT_NE(starter_end, changes.end());
  EXPECT_EQ(starter_end->cause, CommandCause::disconnect);

  b.close();  // a clean close releases too
  ASSERT_TRUE(eventually([&] { return !fake.command_active(kLanding); }));
  EXPECT_EQ(fake.command_changes().back().cause, CommandCause::disconnect);
  EXPECT_TRUE(eventually([&] { return fake.websocket_clients() == 0; }));
}

TEST(FakeWebApi, ACommandWithADurationEndsByItself) {
  Session session;
  ASSERT_TRUE(session.connected());
  auto& [fake, ws] = session;
  const auto starter = id(fake, kStarter);
  expect_error(ws.call("command_set_is_active", cmds({{{"id", starter}, {"is_active", true}, {"duration", -1}}})),
               "duration_out_of_range");
  expect_error(ws.call("command_set_is_active", cmds({{{"id", starter}, {"is_active", true}, {"duration", 11}}})),
               "duration_out_of_range");
  expect_error(ws.call("command_set_is_active", cmds({{{"id", 12345}, {"is_active", true}}})), "invalid_command_id");
  EXPECT_TRUE(fake.command_changes().empty());

  expect_success(ws.call("command_set_is_active", cmds({{{"id", starter}, {"is_active", true}, {"duration", 0.2}}})));
  EXPECT_TRUE(fake.command_active(kStarter));
  ASSERT_TRUE(eventually([&] { return !fake.command_active(kStarter); }));
  auto changes = fake.command_changes();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].duration, 0.2);
  EXPECT_EQ(changes[1].cause, CommandCause::duration_elapsed);
  EXPECT_GE(changes[1].time - changes[0].time, 200ms);

  // Duration 0: pressed and released at once.
  expect_success(ws.call("command_set_is_active", cmds({{{"id", starter}, {"is_active", true}, {"duration", 0}}})));
  EXPECT_FALSE(fake.command_active(kStarter));
  changes = fake.command_changes();
  ASSERT_EQ(changes.size(), 4u);
  EXPECT_TRUE(changes[2].is_active);
  EXPECT_FALSE(changes[3].is_active);
  EXPECT_EQ(changes[3].cause, CommandCause::duration_elapsed);
}

// --- sessions ------------------------------------------------------------------------------

TEST(FakeWebApi, RestartGivesNewIdsClosesEverySocketAndForgetsEverything) {
  Session session;
  ASSERT_TRUE(session.connected());
  auto& [fake, ws] = session;
  const auto old_zulu = id(fake, kZulu);
  const auto old_starter = id(fake, kStarter);
  expect_success(ws.call("dataref_subscribe_values", refs({{{"id", old_zulu}}})));
  expect_success(ws.call("command_set_is_active", cmds({{{"id", old_starter}, {"is_active", true}}})));

  fake.restart();
  EXPECT_TRUE(ws.wait_closed());
  EXPECT_EQ(fake.websocket_clients(), 0u);
  EXPECT_FALSE(fake.command_active(kStarter));
  EXPECT_EQ(fake.command_changes().back().cause, CommandCause::restart);
  EXPECT_NE(id(fake, kZulu), old_zulu);
  EXPECT_NE(id(fake, kStarter), old_starter);
  const Reply lookup = get(fake.port(), "/api/v3/datarefs?filter[name]=" + std::string(kZulu));
  EXPECT_EQ(lookup.parsed()["data"][0]["id"], id(fake, kZulu));

  WsClient again;
  ASSERT_EQ(again.connect(fake.port()), 101);
  expect_error(again.call("dataref_subscribe_values", refs({{{"id", old_zulu}}})), "invalid_dataref_id");
  expect_error(again.call("command_set_is_active", cmds({{{"id", old_starter}, {"is_active", true}}})),
               "invalid_command_id");
  EXPECT_EQ(fake.dataref_subscribers(kZulu), 0u);  // the old subscription is gone
  expect_success(again.call("dataref_subscribe_values", refs({{{"id", id(fake, kZulu)}}})));
  EXPECT_EQ(again.update_with(id(fake, kZulu)), (json{{key(fake, kZulu), 43200.0}}));
}

TEST(FakeWebApi, DroppedConnectionsKeepTheIds) {
  Session session;
  ASSERT_TRUE(session.connected());
  auto& [fake, ws] = session;
  const auto zulu = id(fake, kZulu);
  expect_success(ws.call("command_set_is_active", cmds({{{"id", id(fake, kStarter)}, {"is_active", true}}})));
  fake.drop_connections();
  EXPECT_TRUE(ws.wait_closed());
  EXPECT_FALSE(fake.command_active(kStarter));
  EXPECT_EQ(fake.command_changes().back().cause, CommandCause::disconnect);
  EXPECT_EQ(id(fake, kZulu), zulu);
  WsClient again;
  ASSERT_EQ(again.connect(fake.port()), 101);
  expect_success(again.call("dataref_subscribe_values", refs({{{"id", zulu}}})));
  EXPECT_TRUE(again.update_with(zulu).is_object());
}

TEST(FakeWebApi, ARestartedXPlaneComesBackOnTheSamePort) {
  std::uint16_t port = 0;
  WsClient ws;
  {
    FakeWebApi first(quick());
    port = first.port();
    ASSERT_EQ(ws.connect(port), 101);
  }
  EXPECT_TRUE(ws.wait_closed());
  FakeWebApiOptions o = quick();
  o.port = port;
  FakeWebApi second(o);
  EXPECT_EQ(second.port(), port);
  EXPECT_EQ(get(port, "/api/capabilities").status, 200);
}

TEST(FakeWebApi, ForbiddenAnswers403ToEveryRequestAndTheUpgrade) {
  FakeWebApiOptions o = quick();
  o.forbidden = true;
  FakeWebApi fake(o);
  fill(fake);
  for (const std::string target : {"/api/capabilities", "/api/v3/datarefs?filter[name]=sim/time/zulu_time_sec",
                                   "/api/v3/datarefs/1/value", "/api/v2/commands", "/nowhere"}) {
    const Reply r = get(fake.port(), target);
    EXPECT_EQ(r.status, 403) << target;
    EXPECT_EQ(r.parsed()["error_code"], "forbidden") << target;
    EXPECT_TRUE(r.parsed().contains("error_message")) << target;
  }
  WsClient refused, ws;
  EXPECT_EQ(refused.connect(fake.port()), 403);
  fake.set_forbidden(false);
  EXPECT_EQ(get(fake.port(), "/api/capabilities").status, 200);
  EXPECT_EQ(ws.connect(fake.port()), 101);
  fake.set_forbidden(true);
  EXPECT_EQ(get(fake.port(), "/api/capabilities").status, 403);
}

// --- test controls -------------------------------------------------------------------------

TEST(FakeWebApi, ResultsCanBeBrokenOnPurpose) {
  Session session;
  ASSERT_TRUE(session.connected());
  auto& [fake, ws] = session;
  const std::string subscribe = refs({{{"id", id(fake, kZulu)}}}).dump();
  auto send = [&](int req_id) {
    return ws.send_text(R"({"req_id":)" + std::to_string(req_id) + R"(,"type":"dataref_subscribe_values","params":)" +
                        subscribe + "}");
  };
  auto is_result = [](const json& m) { return m.value("type", "") == "result"; };

  fake.corrupt_results(Corruption::not_json);
  ASSERT_TRUE(send(1));
  auto raw = ws.next();
  ASSERT_TRUE(raw);
  EXPECT_TRUE(raw->parsed().is_discarded()) << raw->text;

  fake.corrupt_results(Corruption::unknown_req_id);
  ASSERT_TRUE(send(2));
  auto stray = ws.take(is_result);
  ASSERT_TRUE(stray);
  EXPECT_NE(stray->parsed()["req_id"], 2);

  fake.corrupt_results(Corruption::binary_frame);
  ASSERT_TRUE(send(3));
  auto binary = ws.take(is_result);
  ASSERT_TRUE(binary);
  EXPECT_TRUE(binary->binary);
  EXPECT_EQ(binary->parsed()["req_id"], 3);

  fake.corrupt_results(Corruption::dropped);
  ASSERT_TRUE(send(4));
  ASSERT_TRUE(send(5));
  auto after = ws.take(is_result);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->parsed()["req_id"], 5) << "4 was never answered";

  // Updates may come between: the raw frame is found among what arrives.
  fake.send_raw("<html>surprise</html>");
  EXPECT_TRUE(eventually([&] {
    auto f = ws.next(50ms);
    return f && f->text == "<html>surprise</html>";
  }));
}

TEST(FakeWebApi, CountsRequestsAndKeepsTheLastMessages) {
  FakeWebApiOptions o = quick();
  o.kept_messages = 2;
  FakeWebApi fake(o);
  fill(fake);
  get(fake.port(), "/api/capabilities");
  get(fake.port(), "/api/v3/datarefs?filter[name]=" + std::string(kZulu));
  get(fake.port(), "/api/v3/datarefs?filter[name]=sim/none");
  WsClient ws;
  ASSERT_EQ(ws.connect(fake.port()), 101);
  ws.call("dataref_subscribe_values", refs({{{"id", id(fake, kZulu)}}}));
  ws.call("dataref_unsubscribe_values", {{"datarefs", "all"}});
  ws.send_text("not json");
  ASSERT_TRUE(ws.take([](const json& m) { return m.value("type", "") == "result" && !m.contains("req_id"); }));
  EXPECT_EQ(fake.request_count("capabilities"), 1u);
  EXPECT_EQ(fake.request_count("datarefs"), 2u);
  EXPECT_EQ(fake.request_count("websocket"), 1u);
  EXPECT_EQ(fake.request_count("dataref_subscribe_values"), 1u);
  EXPECT_EQ(fake.request_count("dataref_unsubscribe_values"), 1u);
  EXPECT_EQ(fake.request_count("malformed"), 1u);
  EXPECT_EQ(fake.request_count("command_set_is_active"), 0u);
  EXPECT_EQ(fake.request_counts().size(), 6u);
  const auto kept = fake.received_messages();
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(json::parse(kept[0])["type"], "dataref_unsubscribe_values");
  EXPECT_EQ(kept[1], "not json");
}

TEST(FakeWebApi, TablesRefuseValuesThatDoNotFitTheirType) {
  FakeWebApi fake(quick());
  EXPECT_THROW(fake.add_dataref("a", {"float", std::vector<double>{1}, true}), std::invalid_argument);
  EXPECT_THROW(fake.add_dataref("a", {"string", 1.0, true}), std::invalid_argument);
  fake.add_dataref("b", {"int_array", std::vector<double>{1.9, -2.5}, true});
  EXPECT_EQ(std::get<std::vector<double>>(fake.value("b")), (std::vector<double>{1, -2}));  // truncated, as C
  EXPECT_THROW(fake.set_value("b", std::vector<double>{1}), std::invalid_argument);  // an array keeps its size
  EXPECT_THROW(fake.set_value("none", 1.0), std::out_of_range);
}

}  // namespace
}  // namespace pb::xplane::web::testing
