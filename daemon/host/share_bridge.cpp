#include "daemon/host/share_bridge.hpp"

#include "daemon/service/log.hpp"

namespace pb::daemon {

ShareBridge::ShareBridge(boost::asio::io_context& loop, mqtt::ShareConfig config, std::string panel)
    : config_(std::move(config)), link_(std::make_unique<mqtt::MqttLink>(loop, config_, std::move(panel), *this)) {}

ShareBridge::~ShareBridge() = default;

std::optional<std::string> ShareBridge::start() {
  log::notice("share link: connecting to " + config_.broker.text());
  return link_->start();
}

void ShareBridge::attach(PanelRuntime& runtime) {
  runtime_ = &runtime;
  gives_.clear();
  takes_.clear();
  for (auto id : runtime.shared_gives()) gives_.push_back(runtime.names().name(id));
  for (auto id : runtime.shared_takes()) takes_.push_back(runtime.names().name(id));
  for (const auto& problem : link_->set_datarefs(mqtt::number_datarefs(gives_), mqtt::number_datarefs(takes_)))
    log::warning("share link: " + problem);
  runtime.set_share(this);
  runtime.send_shared_state();
  // What the link holds fresh now is the new runtime's too (a reload does not park a lamp).
  for (std::size_t t = 0; t < takes_.size(); ++t)
    if (const auto info = link_->take_info(t); info.fresh) runtime.on_shared_value(t, info.value);
}

void ShareBridge::detach() {
  if (runtime_) runtime_->set_share(nullptr);
  runtime_ = nullptr;
}

void ShareBridge::stop() {
  detach();
  link_->stop();
}

std::string ShareBridge::state_text() const {
  return link_->state_text() + ", gives " + std::to_string(gives_.size()) + ", takes " + std::to_string(takes_.size());
}

nlohmann::json ShareBridge::status_json() const {
  const auto c = link_->counters();
  nlohmann::json j;
  j["connected"] = link_->connected();
  j["broker"] = config_.broker.text();
  j["state"] = link_->state_text();
  nlohmann::json gives = nlohmann::json::array(), takes = nlohmann::json::array();
  for (std::size_t g = 0; g < gives_.size(); ++g)
    gives.push_back({{"name", gives_[g]}, {"also_given_by", link_->also_given_by(g)}});
  for (std::size_t t = 0; t < takes_.size(); ++t) {
    const auto info = link_->take_info(t);
    takes.push_back({{"name", takes_[t]}, {"publisher", info.publisher}, {"fresh", info.fresh}});
  }
  j["gives"] = gives;
  j["takes"] = takes;
  j["published"] = c.published;
  j["received"] = c.received;
  j["refused"] = c.refused_malformed + c.refused_oversized;
  j["reconnects"] = c.reconnects;
  return j;
}

void ShareBridge::give(std::size_t give, double value) { link_->publish(give, value); }
void ShareBridge::withdraw(std::size_t give) { link_->withdraw(give); }

void ShareBridge::on_value(std::size_t take, double value) {
  if (runtime_) runtime_->on_shared_value(take, value);
}

void ShareBridge::on_stale(std::size_t take) {
  if (runtime_) runtime_->on_shared_stale(take);
}

void ShareBridge::on_link_state(bool connected, std::string_view why) {
  if (connected) log::notice("share link: " + std::string(why));
  else log::warning("share link: " + std::string(why));
}

void ShareBridge::on_connected() {
  if (runtime_) runtime_->send_shared_state();
}

void ShareBridge::on_conflict(std::string_view dataref, const std::vector<std::string>& panels) {
  std::string who;
  for (const auto& p : panels) who += (who.empty() ? "" : ", ") + p;
  conflicts_[std::string(dataref)] = panels;
  log::warning("share link: " + std::string(dataref) + " is given by several panels: " + who +
               " (give each dataref from one panel: take it out of publish: on the others)");
}

}  // namespace pb::daemon
