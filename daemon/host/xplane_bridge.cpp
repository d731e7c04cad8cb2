#include "daemon/host/xplane_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "daemon/service/log.hpp"
#include "links/xplane/udp/xplane_wire.hpp"

namespace pb::daemon {

namespace {
// A text changes at a person's pace (a tuned station, a loaded aircraft): its elements are
// asked for at this rate, not at the gauges'.
constexpr double kTextRateHz = 5;
// The ICAO designator has at most 4 letters; 8 bytes hold it with room.
constexpr int kAircraftIcaoLength = 8;
}  // namespace

XPlaneBridge::XPlaneBridge(boost::asio::io_context& loop, xplane::XPlaneConfig config)
    : config_(std::move(config)),
      link_(std::make_unique<xplane::XPlaneLink>(loop, config_, *this)),
      reporter_(loop, config_) {
  if (config_.web) web_ = std::make_unique<xplane::web::WebApiLink>(loop, *config_.web, kWebReconnect, web_listener_);
}

XPlaneBridge::~XPlaneBridge() = default;

std::optional<std::string> XPlaneBridge::start() {
  auto err = link_->start();
  reporter_.start();
  if (web_) {
    if (!xplane::web::is_loopback_host(config_.web->host)) log::notice(xplane::web::forwarded_port_notice(*config_.web));
    log::info("X-Plane Web API: connecting to " + config_.web->url() + " (held commands, texts, the aircraft)");
    web_->start();
  }
  return err;
}

std::string XPlaneBridge::state_text() const {
  std::string s = reporter_.text();
  if (web_) s += "; Web API " + web_->state_text();
  if (aircraft_known_) s += "; aircraft " + (aircraft_.empty() ? std::string("with no ICAO type") : aircraft_);
  return s;
}

nlohmann::json XPlaneBridge::status_json() const {
  const auto c = link_->counters();
  nlohmann::json j;
  j["live"] = link_->live();
  if (auto ep = link_->sim_endpoint()) j["host"] = ep->address().to_string() + ":" + std::to_string(ep->port());
  else j["host"] = nullptr;
  j["packets_in"] = c.packets_in;
  j["values_in"] = c.values_in;
  j["drefs_out"] = c.drefs_out;
  j["cmnds_out"] = c.cmnds_out;
  j["subscribes"] = c.subscribes_sent;
  j["resubscribes"] = c.resubscribes;
  j["dropped"] = c.dropped_foreign + c.dropped_wrong_header + c.dropped_truncated + c.dropped_oversized +
                 c.dropped_malformed + c.dropped_unknown_index;
  j["send_errors"] = c.send_errors;
  j["aircraft"] = aircraft_known_ ? nlohmann::json(aircraft_) : nlohmann::json(nullptr);
  if (web_) {
    const auto w = web_->counters();
    nlohmann::json held = nlohmann::json::array();
    for (const auto& [name, n] : held_) held.push_back(name);
    j["web"] = {{"url", config_.web->url()},    {"connected", web_->connected()}, {"state", web_->state_text()},
                {"version", web_->version()},   {"problem", web_problem_},         {"held", held},
                {"connects", w.connects},       {"updates", w.updates},            {"failed", w.results_failed},
                {"commands_begun", w.commands_begun}, {"commands_ended", w.commands_ended}};
  } else {
    j["web"] = nullptr;
  }
  return j;
}

void XPlaneBridge::attach(PanelRuntime& runtime) {
  runtime_ = &runtime;
  runtime.set_sim_link(this);
  std::unordered_map<std::string, double> known;  // what the previous runtime was given
  for (std::size_t s = 0; s < slot_names_.size(); ++s)
    if (!std::isnan(slot_values_[s])) known.emplace(slot_names_[s], slot_values_[s]);
  std::vector<xplane::Subscription> wanted;
  slot_ids_.clear();
  slot_names_ = runtime.sim_datarefs();
  for (auto& name : runtime.followed_datarefs()) slot_names_.push_back(std::move(name));
  slot_values_.assign(slot_names_.size(), std::nan(""));
  packet_.clear();
  packet_.reserve(xplane::wire::kMaxRrefPairs);
  // What the sim sent is handed over only while the link is live: those values were measured
  // since the last outage. A silent link's last values are stale; the new runtime waits.
  const bool live = link_->live();
  for (std::size_t s = 0; s < slot_names_.size(); ++s) {
    wanted.push_back({slot_names_[s], config_.rate_hz});
    slot_ids_.push_back(*runtime.names().find(slot_names_[s]));
    if (auto it = known.find(slot_names_[s]); live && it != known.end()) {
      slot_values_[s] = it->second;
      runtime.on_sim_value(slot_ids_[s], it->second);
    }
  }
  set_texts(runtime);
  if (!web_)
    for (const auto& [t, e] : element_slots_)
      wanted.push_back({texts_[t].name + "[" + std::to_string(e) + "]", kTextRateHz});
  for (const auto& problem : link_->set_subscriptions(wanted)) log::warning("X-Plane link: " + problem);
  runtime.on_sim_state(live, live ? "X-Plane data flowing" : "waiting for X-Plane data");
  if (live) runtime.send_local_state();
  if (web_) {
    web_->set_commands(held_commands_of(runtime));
    // A key held across the reload stays held by the new panel's button (until it is
    // released); a command the new panel does not hold ends now.
    for (auto it = held_.begin(); it != held_.end();) {
      const auto n = runtime.adopt_hold(it->first);
      if (n > 0) {
        it->second = static_cast<int>(n);
        ++it;
      } else {
        web_->end_command(it->first);
        log::info("X-Plane Web API: " + it->first + " ended: the reloaded panel does not hold it");
        it = held_.erase(it);
      }
    }
  }
}

void XPlaneBridge::set_texts(PanelRuntime& runtime) {
  std::unordered_map<std::string, std::string> known;  // whole, since the last outage
  for (const auto& t : texts_)
    if (t.whole) known.emplace(t.name, t.value);
  texts_.clear();
  element_slots_.clear();
  for (const auto& t : runtime.sim_texts()) texts_.push_back({.name = t.name, .id = *runtime.names().find(t.name), .length = t.length, .udp = {}, .value = {}});
  // The aircraft comes with the Web API (one value on its socket, the UDP subscriptions stay
  // exactly the panel's), or over UDP when the panel's animations follow it (aircraft:).
  if ((web_ || runtime.follows_aircraft()) && std::none_of(texts_.begin(), texts_.end(), [](const Text& t) { return t.name == kAircraftIcao; }))
    texts_.push_back({.name = kAircraftIcao, .id = kNoDataref, .length = kAircraftIcaoLength, .udp = {}, .value = {}});
  std::vector<std::string> names;
  for (std::uint32_t t = 0; t < texts_.size(); ++t) {
    names.push_back(texts_[t].name);
    if (web_) continue;
    texts_[t].udp.emplace(texts_[t].length);
    for (int e = 0; e < texts_[t].length; ++e) element_slots_.emplace_back(t, e);
  }
  if (web_) web_->set_datarefs(names);
  const bool flowing = web_ ? web_->connected() : link_->live();
  for (std::uint32_t t = 0; t < texts_.size(); ++t)
    if (auto it = known.find(texts_[t].name); flowing && it != known.end()) on_text(t, it->second);
  runtime.set_aircraft(aircraft_known_ ? std::optional<std::string>(aircraft_) : std::nullopt);
}

std::vector<std::string> XPlaneBridge::held_commands_of(const PanelRuntime& runtime) const {
  std::vector<std::string> names;
  for (const auto& in : runtime.panel().inputs)
    if (in.kind == config::InputKind::command && in.hold &&
        std::find(names.begin(), names.end(), in.command) == names.end())
      names.push_back(in.command);
  return names;
}

void XPlaneBridge::detach() {
  if (runtime_) runtime_->set_sim_link(nullptr);
  runtime_ = nullptr;
}

void XPlaneBridge::stop() {
  detach();
  reporter_.stop();
  if (web_) web_->stop();  // every held command ends
  held_.clear();
  link_->stop();
}

void XPlaneBridge::write_dataref(const std::string& name, double value) { link_->write_dataref(name, value); }

void XPlaneBridge::send_command(const std::string& command) { link_->send_command(command); }

std::optional<std::string> XPlaneBridge::begin_command(const std::string& command) {
  if (!web_) {
    link_->send_command(command);  // UDP cannot hold it: it fires once (check says so)
    return std::nullopt;
  }
  std::string why;
  if (!web_->begin_command(command, &why)) return why;
  ++held_[command];
  return std::nullopt;
}

void XPlaneBridge::end_command(const std::string& command) {
  auto it = held_.find(command);
  if (!web_ || it == held_.end()) return;
  if (--it->second > 0) return;  // another button still holds it
  held_.erase(it);
  web_->end_command(command);
}

void XPlaneBridge::on_value(std::size_t slot, std::string_view, double value) {
  if (slot < slot_ids_.size()) {
    slot_values_[slot] = value;
    packet_.emplace_back(slot_ids_[slot], value);
    return;
  }
  const std::size_t e = slot - slot_ids_.size();
  if (e >= element_slots_.size()) return;
  const auto [t, element] = element_slots_[e];
  auto& udp = texts_[t].udp;
  if (udp && udp->on_element(element, value)) on_text(t, udp->text());
}

void XPlaneBridge::on_text(std::size_t t, std::string_view value) {
  auto& text = texts_[t];
  text.value = std::string(value);
  text.whole = true;
  if (text.name == kAircraftIcao && (!aircraft_known_ || value != aircraft_)) {
    aircraft_ = std::string(value);
    aircraft_known_ = true;
    log::notice("X-Plane: aircraft " + (aircraft_.empty() ? std::string("with no ICAO type (acf_ICAO is empty)") : aircraft_) +
                " loaded");
    if (runtime_) runtime_->set_aircraft(aircraft_);
  }
  if (runtime_ && text.id != kNoDataref) runtime_->on_sim_text(text.id, value);
}

void XPlaneBridge::texts_lost() {
  for (auto& t : texts_) {
    t.whole = false;
    if (t.udp) t.udp->reset();
  }
  aircraft_known_ = false;  // X-Plane may come back with another one
  if (runtime_) {
    runtime_->on_sim_texts_outage();
    runtime_->set_aircraft(std::nullopt);
  }
}

void XPlaneBridge::holds_lost() {
  if (held_.empty()) return;
  std::string names;
  for (const auto& [name, n] : held_) names += (names.empty() ? "" : ", ") + name;
  held_.clear();
  if (runtime_) runtime_->on_holds_lost();
  log::warning("X-Plane Web API: X-Plane let go of " + names +
               " with the connection; a key still held must be released and pressed again (nothing is begun by itself)");
}

void XPlaneBridge::on_values_done() {
  // One packet, one evaluation, now: a frame's later packets do not delay its first.
  if (runtime_) runtime_->on_sim_values(packet_);
  packet_.clear();
}

void XPlaneBridge::on_link_state(bool live, std::string_view why) {
  reporter_.on_link_state(live, why, *link_);
  if (!live && !web_) texts_lost();  // they came over UDP
  if (!runtime_) return;
  runtime_->on_sim_state(live, why);
  // X-Plane (perhaps a restarted one) learns where every lever and switch of the panel is.
  if (live) runtime_->send_local_state();
}

void XPlaneBridge::on_resubscribed() {
  if (runtime_) runtime_->send_local_state();
}

void XPlaneBridge::on_send_failing(bool failing, std::string_view what, std::string_view advice) {
  reporter_.on_send_failing(failing, what, advice);
}

void XPlaneBridge::WebListener::on_link_state(bool connected, std::string_view why) {
  if (connected) {
    bridge.web_problem_.clear();
    log::notice(std::string(why));
    return;
  }
  bridge.web_problem_ = std::string(why);
  log::warning(std::string(why));
  bridge.texts_lost();
  bridge.holds_lost();
}

void XPlaneBridge::WebListener::on_text(std::size_t slot, std::string_view text) {
  if (slot < bridge.texts_.size()) bridge.on_text(slot, text);
}

void XPlaneBridge::WebListener::on_outage() { bridge.texts_lost(); }

void XPlaneBridge::WebListener::on_problem(std::string_view what) {
  bridge.web_problem_ = std::string(what);
  log::warning("X-Plane Web API: " + std::string(what));
}

}  // namespace pb::daemon
