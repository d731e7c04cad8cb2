// WebConsole: the server, the state as JSON, the test mode and its owners (see web_console.hpp).
#include "daemon/console/web/web_console.hpp"

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "daemon/console/web/console_learn.hpp"
#include "daemon/console/web/console_message.hpp"
#include "daemon/runtime/console_view.hpp"
#include "daemon/service/log.hpp"
#include "daemon/runtime/panel_runtime.hpp"
#include "daemon/console/web/server/token_file.hpp"

namespace pb::daemon {

using nlohmann::json;

WebConsole::WebConsole(ConsoleHost& host, Options options)
    : host_(host), options_(std::move(options)), tests_(options_.test_idle) {}

WebConsole::~WebConsole() { stop(); }

std::optional<std::string> WebConsole::start() {
  web::ServerOptions so;
  so.host = options_.host;
  so.port = options_.port;
  if (!web::is_loopback_address(options_.host)) {
    // Beyond loopback every request needs the token.
    token_path_ = options_.token_file ? *options_.token_file : web::default_token_path(host_.runtime()->panel().panel);
    auto t = web::load_or_create_token(token_path_);
    if (!t.error.empty()) return "web console: " + t.error;
    so.token = t.token;
    token_required_ = true;
    if (t.created) log::notice("web console: new token in " + token_path_ + " (mode 0600)");
  }
  server_ = std::make_unique<web::WebServer>(host_.loop(), so, *this);
  if (auto err = server_->start()) return err;
  idle_timer_ = std::make_unique<boost::asio::steady_timer>(host_.loop());
  const std::string shown = options_.host.find(':') != std::string::npos ? "[" + options_.host + "]" : options_.host;
  log::notice("web console on http://" + shown + ":" + std::to_string(server_->port()) + "/" +
              (token_required_ ? " (token: " + token_path_ + ")" : " (loopback only)") +
              (options_.read_only ? ", read-only" : ""));
  return std::nullopt;
}

void WebConsole::stop() {
  end_tests(tests_.release_all());
  if (idle_timer_) idle_timer_->cancel();
  if (server_) server_->stop();
}

std::uint16_t WebConsole::port() const { return server_ ? server_->port() : 0; }

void WebConsole::after_reload(bool ok) {
  (void)ok;
  tests_.forget();  // the old runtime ended them; indices may differ now
  if (server_) server_->push_now();
}

namespace {

json points(const config::Points& p) {
  json a = json::array();
  for (const auto& [x, y] : p) a.push_back({x, y});
  return a;
}

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

}  // namespace

std::string WebConsole::state_json() {
  auto* rt = host_.runtime();
  if (!rt) return "{}";
  ConsoleView v;
  rt->console_view(v);
  json j;
  j["type"] = "state";
  j["t"] = rt->now();
  j["panel"] = v.panel;
  j["file"] = v.file;
  j["reloads"] = host_.reloads();
  j["read_only"] = options_.read_only;
  j["status"] = rt->status().line();
  j["clients"] = server_ ? server_->websocket_clients() : 0;
  std::string why;
  j["can_save"] = can_save(&why);
  j["save_note"] = why;
  json devices = json::array();
  for (const auto& d : v.devices) {
    json chans = json::array();
    for (const auto& c : d.channels)
      chans.push_back({{"name", c.name},
                       {"input", c.input},
                       {"mapped", c.mapped},
                       {"bound", c.bound},
                       {"detail", c.detail},
                       {"raw", c.raw},
                       {"changes", c.changes}});
    devices.push_back({{"name", d.name},
                       {"driver", d.driver},
                       {"state", d.state},
                       {"reason", d.reason},
                       {"counters",
                        {{"samples", d.counters.samples_in},
                         {"writes", d.counters.writes_out},
                         {"errors", d.counters.errors},
                         {"reconnects", d.counters.reconnects},
                         {"dropped", d.counters.dropped}}},
                       {"channels", chans}});
  }
  j["devices"] = devices;
  json inputs = json::array();
  for (const auto& in : v.inputs)
    inputs.push_back({{"label", in.label},
                      {"kind", in.kind},
                      {"to", in.to},
                      {"from", in.from},
                      {"raw", in.raw},
                      {"value", in.value},
                      {"calibrate", points(in.calibrate)},
                      {"centre", optional_number(in.centre)}});
  j["inputs"] = inputs;
  json datarefs = json::array();
  for (const auto& d : v.datarefs)
    // Never measured: no value (null, shown as '-' as the terminal does), not a 0 that looks like data.
    datarefs.push_back({{"name", d.name},
                        {"value", d.freshness == "unknown" ? nlohmann::json(nullptr) : nlohmann::json(d.value)},
                        {"freshness", d.freshness},
                        {"writer", d.writer}});
  j["datarefs"] = datarefs;
  json blocks = json::array();
  for (const auto& b : v.blocks) blocks.push_back({{"name", b.name}, {"angle", b.angle}, {"visible", b.visible}});
  j["blocks"] = blocks;
  json outputs = json::array();
  for (std::size_t i = 0; i < v.outputs.size(); ++i) {
    const auto& o = v.outputs[i];
    json lim = o.limits ? json::array({o.limits->first, o.limits->second}) : json(nullptr);
    const auto owner = tests_.holder(i);
    outputs.push_back({{"label", o.label},
                       {"from", o.from},
                       {"to", o.to},
                       {"driver", o.driver},
                       {"kind", o.kind},
                       {"units", o.units},
                       {"from_value", o.from_value},
                       {"position", o.position},
                       {"device_value", o.device_value},
                       {"parked", o.parked},
                       {"waiting", o.waiting},
                       {"testing", o.testing},
                       {"tester", owner ? json(*owner) : json(nullptr)},
                       {"calibrate", points(o.calibrate)},
                       {"limits", lim},
                       {"park", optional_number(o.park)},
                       {"slew", o.slew},
                       {"lamp_on", optional_number(rt->lamp_on_value(i))}});
  }
  j["outputs"] = outputs;
  j["xplane"] = host_.sim_link_json();
  j["share"] = host_.share_link_json();
  return j.dump();
}

web::HttpReply WebConsole::get(std::string_view target) {
  const auto path = target.substr(0, target.find('?'));
  if (path == "/api/snapshot") return {200, state_json()};
  if (path == "/api/file") return file_reply();
  return {404, json{{"error", "no such API: " + std::string(path)}}.dump()};
}

web::HttpReply WebConsole::post(std::string_view target, std::string_view body) {
  const auto path = target.substr(0, target.find('?'));
  if (path == "/api/save") {
    if (options_.read_only) return {403, json{{"error", "this console is read-only (web: { read_only: true })"}}.dump()};
    return save(body);
  }
  return {404, json{{"error", "no such API: " + std::string(path)}}.dump()};
}

std::string WebConsole::learn(std::string_view op) {
  auto* rt = host_.runtime();
  if (!rt) return console_reply(op, "no panel");
  if (op == "learn_start") {
    // One learn at a time: a Start from any page starts the extremes again.
    rt->learn_mark();
    learn_reloads_ = host_.reloads();
    return console_reply(op, "");
  }
  if (!learn_reloads_) return console_reply(op, "press Start first, then move the control");
  if (*learn_reloads_ != host_.reloads()) return console_reply(op, "the panel reloaded since Start: press Start again");
  ConsoleView v;
  rt->console_view(v);
  const auto pick = pick_learned(v);
  if (!pick) return console_reply(op, "nothing moved since Start: move the control, then Pick");
  return console_reply(op, "",
                       json{{"pick",
                             {{"device", pick->device},
                              {"channel", pick->channel},
                              {"key", pick->key()},
                              {"min", pick->lo},
                              {"max", pick->hi},
                              {"changes", pick->changes},
                              {"switch", pick->is_switch}}}});
}

std::optional<std::string> WebConsole::test(std::uint64_t client, std::size_t output, double value) {
  auto* rt = host_.runtime();
  if (!rt) return "no panel";
  if (auto h = tests_.holder(output); h && *h != client) return "another console is testing this output";
  if (auto err = rt->test_output(output, value)) return err;
  tests_.move(output, client, rt->now());
  arm_idle();
  return std::nullopt;
}

std::string WebConsole::message(std::uint64_t client, std::string_view text) {
  const ConsoleMessage m = read_console_message(text);
  if (!m.error.empty()) return console_reply(m.op, m.error);
  const std::string& op = m.op;
  if (op == "ping") return "";
  if (op == "learn_start" || op == "learn_pick") return learn(op);  // changes nothing: read-only too
  if (options_.read_only) return console_reply(op, "this console is read-only (web: { read_only: true })");
  auto* rt = host_.runtime();
  if (!rt) return console_reply(op, "no panel");
  if (op == "test") {
    if (auto err = test(client, *m.output, m.value)) return console_reply(op, *err);
    return console_reply(op, "");
  }
  if (op == "set_zero") {
    if (!tests_.holds(*m.output, client))
      return console_reply(op, "set zero is part of the test mode: put the output in test mode from this page first");
    if (auto err = rt->set_zero(*m.output)) return console_reply(op, *err);
    tests_.touch(*m.output, client, rt->now());
    arm_idle();
    if (server_) server_->push_now();
    return console_reply(op, "");
  }
  if (op == "test_end") {
    if (tests_.release(*m.output, client)) end_tests({*m.output});
    return console_reply(op, "");
  }
  if (op == "test_end_all") {
    end_tests(tests_.release_client(client));
    return console_reply(op, "");
  }
  // lamps: every lamp lit (the annunciator test); on:false gives them back.
  ConsoleView v;
  rt->console_view(v);
  std::string error;
  for (std::size_t o = 0; o < v.outputs.size(); ++o) {
    auto lit = rt->lamp_on_value(o);
    if (!lit) continue;
    if (m.on) {
      if (auto err = test(client, o, *lit)) error = *err;
    } else if (tests_.release(o, client)) {
      end_tests({o});
    }
  }
  return console_reply(op, error);
}

void WebConsole::end_tests(const std::vector<std::size_t>& outputs) {
  auto* rt = host_.runtime();
  if (!rt) return;
  for (auto o : outputs) rt->end_test(o);
}

void WebConsole::client_closed(std::uint64_t client) { end_tests(tests_.release_client(client)); }

void WebConsole::arm_idle() {
  auto* rt = host_.runtime();
  const auto due = tests_.next_idle();
  if (!idle_timer_ || !rt || !due) return;
  // One wake-up when the oldest move goes idle (moves since only push it later: checked then).
  idle_timer_->expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(std::max(0.0, *due - rt->now()))));
  idle_timer_->async_wait([this](const boost::system::error_code& ec) {
    if (ec) return;
    auto* rt = host_.runtime();
    if (!rt) return;
    const auto idle = tests_.release_idle(rt->now());
    if (!idle.empty())
      log::notice("console: test mode idle for " + std::to_string(static_cast<int>(tests_.idle_seconds())) +
                  " s: output back to its inputs");
    end_tests(idle);
    arm_idle();
  });
}

}  // namespace pb::daemon
