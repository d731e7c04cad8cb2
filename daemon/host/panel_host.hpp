#pragma once
// The process around a PanelRuntime: the Asio loop, signals (SIGHUP reload, SIGTERM/SIGINT
// stop), sd_notify and the watchdog, the periodic STATUS= line, the output recorder that
// outlives reloads, and a bounded run time. `run` and `demo` are both a PanelHost.
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "daemon/console/web/console_host.hpp"
#include "daemon/runtime/panel_runtime.hpp"
#include "daemon/service/sd_notify.hpp"
#include "daemon/host/share_bridge.hpp"
#include "daemon/host/xplane_bridge.hpp"

namespace pb::daemon {

class WebConsole;
struct WebConsoleOptions;

class PanelHost final : public ConsoleHost {
 public:
  struct Options {
    std::string config;
    std::optional<double> duration;
    std::optional<std::string> record;
    // Called every `view_period` seconds with the live runtime and the X-Plane link's state in
    // words (sim_link_text()), for the demo's and monitor's views.
    std::function<void(const PanelRuntime&, const std::string& sim_link)> on_view;
    double view_period = 0.25;
    // `--web [ADDR:]PORT`: the web console (also on with a `web:` section in the panel file).
    std::optional<std::string> web;
    bool console = true;  // false: no console even with `web:` (monitor)
    // Applied to the panel after it is read, before anything is built: `monitor DEVICE` keeps
    // only that device and its inputs (nothing else is opened) and drops the sim section.
    std::function<void(config::PanelConfig&)> transform;
  };

  explicit PanelHost(Options options);
  ~PanelHost() override;
  // Loads, starts and runs until stopped. Returns the exit code: 0 after a clean stop, 2 when
  // the panel file is invalid at start, 1 when it cannot run.
  int run();
  // Re-reads the panel file; keeps the running panel if the new one is invalid. True if reloaded.
  bool reload() override;
  void request_stop(const char* why);

  boost::asio::io_context& loop() override { return loop_; }
  // "waiting for a beacon on 239.255.1.1:49707 (host: auto)", "live (HOST:PORT)",
  // "stale for N s (...)", or "none (the panel has no sim: section)".
  std::string sim_link_text() const;
  // STATUS=: the runtime's line and the link's state.
  std::string status_line() const;
  PanelRuntime* runtime() override { return runtime_.get(); }
  XPlaneBridge* xplane() { return xplane_.get(); }
  const std::string& config_path() const override { return options_.config; }
  std::uint64_t reloads() const override { return reloads_; }
  nlohmann::json sim_link_json() const override { return xplane_ ? xplane_->status_json() : nlohmann::json(nullptr); }
  nlohmann::json share_link_json() const override { return share_ ? share_->status_json() : nlohmann::json(nullptr); }
  ShareBridge* share() { return share_.get(); }
  // "connected to H:P, gives N, takes M", or "" without a share: section.
  std::string share_link_text() const;

 private:
  struct Loaded {
    std::unique_ptr<PanelRuntime> runtime;
    std::optional<xplane::XPlaneConfig> xplane;
    std::optional<mqtt::ShareConfig> share;
  };
  Loaded load(Diagnostics& diags);
  void connect_sim(const std::optional<xplane::XPlaneConfig>& cfg);
  void connect_share(const std::optional<mqtt::ShareConfig>& cfg, const std::string& panel);
  void wait_signals();
  void arm_status();
  void arm_watchdog();
  void arm_view();
  // The console the running panel asks for (its `web:` section, `--web` winning over its
  // listen:), nullopt for none; false when --web itself is malformed.
  bool console_wanted(std::optional<WebConsoleOptions>& out) const;
  bool start_console();
  // After a reload: a changed `web:` section restarts the console on the same loop (posted:
  // the save that reloaded is still inside the old console), an unchanged one keeps it.
  void reconsider_console(bool reloaded);

  Options options_;
  boost::asio::io_context loop_;
  drivers::Clock::time_point epoch_ = drivers::Clock::now();
  std::shared_ptr<sim::OutputRecorder> recorder_ = std::make_shared<sim::OutputRecorder>();
  std::shared_ptr<drivers::DriverMemory> memory_ = std::make_shared<drivers::DriverMemory>();  // across reloads
  std::unique_ptr<PanelRuntime> runtime_;
  // Declared after runtime_: destroyed first, so it never points at a dead runtime.
  std::unique_ptr<XPlaneBridge> xplane_;
  std::optional<xplane::XPlaneConfig> xplane_config_;
  std::unique_ptr<ShareBridge> share_;  // after runtime_ too: destroyed before it
  Notifier notifier_;
  boost::asio::signal_set signals_{loop_, SIGHUP, SIGTERM, SIGINT};
  boost::asio::steady_timer status_timer_{loop_}, watchdog_timer_{loop_}, view_timer_{loop_},
      stop_timer_{loop_};
  std::string last_status_;
  bool stopping_ = false;
  std::uint64_t reloads_ = 0;
  // Declared last: destroyed first (it reads the runtime and the link).
  std::unique_ptr<WebConsole> console_;
};

}  // namespace pb::daemon
