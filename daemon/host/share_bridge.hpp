#pragma once
// The share link in a running panel (share: { mqtt }): it belongs to the host (it outlives
// reloads, so a reload only changes what is given and taken), and it feeds whichever
// PanelRuntime is current: the values other panels give onto its bus (each taken dataref its
// own source of freshness), and the values of its own given datarefs out to the broker.
#include <boost/asio/io_context.hpp>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "daemon/runtime/panel_runtime.hpp"
#include "links/mqtt/mqtt_link.hpp"

namespace pb::daemon {

class ShareBridge final : public ShareSink, public mqtt::ShareListener {
 public:
  ShareBridge(boost::asio::io_context& loop, mqtt::ShareConfig config, std::string panel);
  ~ShareBridge() override;
  // Starts the link; nullopt or why it cannot run at all (the panel runs on without it).
  std::optional<std::string> start();
  // Points the link at a (new) runtime: what it gives and takes follow the runtime's lists;
  // the runtime's fresh given values go out (the link sends only what changed).
  void attach(PanelRuntime& runtime);
  void detach();
  void stop();
  const mqtt::ShareConfig& config() const { return config_; }
  // "connected to 127.0.0.1:1883, gives 2, takes 2", "connecting to ... (retry in 2 s: ...)".
  std::string state_text() const;
  nlohmann::json status_json() const;

  // ShareSink
  void give(std::size_t give, double value) override;
  void withdraw(std::size_t give) override;
  // mqtt::ShareListener
  void on_value(std::size_t take, double value) override;
  void on_stale(std::size_t take) override;
  void on_link_state(bool connected, std::string_view why) override;
  void on_connected() override;
  void on_conflict(std::string_view dataref, const std::vector<std::string>& panels) override;

 private:
  mqtt::ShareConfig config_;
  std::unique_ptr<mqtt::MqttLink> link_;
  PanelRuntime* runtime_ = nullptr;
  std::vector<std::string> gives_, takes_;               // the runtime's names, by index
  std::map<std::string, std::vector<std::string>> conflicts_;  // dataref -> the panels giving it
};

}  // namespace pb::daemon
