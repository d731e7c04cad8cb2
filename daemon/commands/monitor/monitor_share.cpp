// `panelbridge monitor --config FILE --share`: the share link alone, beside the running
// service: the broker's state, each dataref the panel gives and takes with the panel(s) giving
// it and its value, live. No device is opened; the link only watches (observe_only: nothing of
// it stays on the broker, the service's session is not touched).
#include <boost/asio/io_context.hpp>
#include <cstdio>

#include "daemon/commands/monitor/live_loop.hpp"
#include "daemon/commands/monitor/monitor.hpp"
#include "daemon/console/terminal/text_table.hpp"
#include "daemon/service/log.hpp"
#include "daemon/validate/panel_check.hpp"
#include "diag/plural.hpp"
#include "links/mqtt/mqtt_link.hpp"

namespace pb::daemon {

namespace {

class ShareMonitor final : public mqtt::ShareListener {
 public:
  ShareMonitor(boost::asio::io_context& loop, mqtt::ShareConfig cfg, const std::string& panel,
               std::vector<std::string> gives, std::vector<std::string> takes)
      : gives_(std::move(gives)), takes_(std::move(takes)), link_(loop, observer(std::move(cfg), panel), panel + "-monitor",
                                                                  *this) {
    // Its own gives are watched as takes: who gives them (this panel's service, and any other).
    auto watched = gives_;
    watched.insert(watched.end(), takes_.begin(), takes_.end());
    for (const auto& problem : link_.set_datarefs({}, mqtt::number_datarefs(watched)))
      log::warning("share link: " + problem);
  }
  std::optional<std::string> start() { return link_.start(); }
  void stop() { link_.stop(); }

  void on_value(std::size_t, double) override {}
  void on_stale(std::size_t) override {}
  void on_link_state(bool connected, std::string_view why) override {
    if (connected) log::notice("share link: " + std::string(why));
    else log::warning("share link: " + std::string(why));
  }
  void on_conflict(std::string_view dataref, const std::vector<std::string>& panels) override {
    std::string who;
    for (const auto& p : panels) who += (who.empty() ? "" : ", ") + p;
    log::warning("share link: " + std::string(dataref) + " is given by several panels: " + who);
  }

  std::string frame(const std::string& title, double t) const {
    std::string s = title + "   t = " + fixed(t, 1) + " s   (Ctrl-C stops)\n\nSHARE   " + link_.state_text() + "\n\n";
    TextTable table({{"GIVES", TextTable::Align::left}, {"given by", TextTable::Align::left}, {"value"}});
    for (std::size_t i = 0; i < gives_.size(); ++i) table.add(row(gives_[i], i));
    s += gives_.empty() ? "  the panel gives nothing\n" : table.render();
    TextTable takes({{"TAKES", TextTable::Align::left}, {"given by", TextTable::Align::left}, {"value"}});
    for (std::size_t i = 0; i < takes_.size(); ++i) takes.add(row(takes_[i], gives_.size() + i));
    s += "\n" + (takes_.empty() ? std::string("  the panel takes nothing\n") : takes.render());
    return s;
  }
  std::string line(double t) const {
    std::string s = "t=" + fixed(t, 1) + " | SHARE " + link_.state_text();
    for (std::size_t i = 0; i < gives_.size() + takes_.size(); ++i) {
      const auto r = row(i < gives_.size() ? gives_[i] : takes_[i - gives_.size()], i);
      s += " | " + r[0] + " " + r[2] + (r[1] == "-" ? "" : " (" + r[1] + ")");
    }
    return s + "\n";
  }

 private:
  static mqtt::ShareConfig observer(mqtt::ShareConfig cfg, const std::string& panel) {
    cfg.observe_only = true;
    cfg.client_id = (cfg.client_id.empty() ? "panelbridge-" + panel : cfg.client_id) + "-monitor";
    return cfg;
  }
  // name, the panel(s) giving it ("a, b": two panels give one dataref), its value or "-".
  std::vector<std::string> row(const std::string& name, std::size_t slot) const {
    const auto info = link_.take_info(slot);
    const bool several = info.publisher.find(", ") != std::string::npos;
    const std::string by = info.publisher.empty() ? "-" : (several ? "SEVERAL: " : "") + info.publisher;
    return {name, by, info.fresh ? fixed(info.value, 4) : "-"};
  }

  std::vector<std::string> gives_, takes_;
  mqtt::MqttLink link_;
};

}  // namespace

int run_monitor_share(const MonitorArgs& args) {
  Diagnostics diags;
  auto panel = config::load_panel(args.config, diags);
  boost::asio::io_context loop;
  CheckedPanel checked;
  if (panel) checked = check_panel(*panel, loop, diags);  // nothing is opened
  std::fputs(diags.format().c_str(), stderr);
  if (!checked.runtime || diags.has_errors()) {
    std::fprintf(stderr, "%s: invalid (%s)\n", args.config.c_str(), count_of(diags.error_count(), "error").c_str());
    return 2;
  }
  if (!checked.share) {
    std::fprintf(stderr, "%s: the panel has no share: { mqtt: ... } section; see the README's 'Several panels, one "
                 "cockpit'\n", args.config.c_str());
    return 2;
  }
  log::set_panel(panel->panel);
  std::vector<std::string> gives, takes;
  for (auto id : checked.runtime->shared_gives()) gives.push_back(checked.runtime->names().name(id));
  for (auto id : checked.runtime->shared_takes()) takes.push_back(checked.runtime->names().name(id));
  checked.runtime.reset();
  ShareMonitor monitor(loop, *checked.share, panel->panel, std::move(gives), std::move(takes));
  run_link_monitor(loop, monitor, "share link", "panelbridge monitor --share", args.duration);
  return 0;
}

}  // namespace pb::daemon
