// `panelbridge monitor --config FILE --sim`: the X-Plane link alone and what it receives for
// the datarefs the panel reads from the sim (and the ones its toggles and encoders follow),
// live. No device is opened: the panel is only built (as `check` does) to learn those names.
// Without a `sim:` section the link uses its defaults (host: auto) and says so. With
// `sim.xplane.web` the Web API too: its state, the aircraft loaded and the panel's texts.
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cstdio>

#include "daemon/service/log.hpp"
#include "daemon/commands/monitor/live_loop.hpp"
#include "daemon/commands/monitor/monitor.hpp"
#include "daemon/console/terminal/screen_log.hpp"
#include "daemon/host/sim_link_reporter.hpp"
#include "daemon/console/terminal/text_table.hpp"
#include "daemon/host/xplane_bridge.hpp"
#include "diag/plural.hpp"

namespace pb::daemon {

namespace {

// The Web API's side: the aircraft and the texts, each "-" until it came whole.
class WebSide final : public xplane::web::WebApiListener {
 public:
  WebSide(boost::asio::io_context& loop, const xplane::web::WebApiConfig& cfg, std::vector<std::string> texts)
      : names_(std::move(texts)), values_(names_.size()), link_(loop, cfg, kWebReconnect, *this) {
    names_.insert(names_.begin(), kAircraftIcao);
    values_.emplace(values_.begin());
    link_.set_datarefs(names_);
  }
  void start() { link_.start(); }
  void stop() { link_.stop(); }
  void on_link_state(bool connected, std::string_view why) override {
    if (!connected) on_outage();
    if (connected) log::notice(std::string(why));
    else log::warning(std::string(why));
  }
  void on_text(std::size_t slot, std::string_view text) override {
    if (slot < values_.size()) values_[slot] = std::string(text);
  }
  void on_outage() override {
    for (auto& v : values_) v.reset();
  }
  void on_problem(std::string_view what) override { log::warning("X-Plane Web API: " + std::string(what)); }
  std::string state() const { return link_.state_text(); }
  std::string aircraft() const { return values_[0] ? *values_[0] : "-"; }
  // The panel's texts (after the aircraft), quoted as they came.
  std::size_t texts() const { return names_.size() - 1; }
  const std::string& name(std::size_t i) const { return names_[i + 1]; }
  std::string text(std::size_t i) const { return values_[i + 1] ? "\"" + *values_[i + 1] + "\"" : "-"; }

 private:
  std::vector<std::string> names_;
  std::vector<std::optional<std::string>> values_;
  xplane::web::WebApiLink link_;
};

class SimMonitor final : public xplane::LinkListener {
 public:
  SimMonitor(boost::asio::io_context& loop, const xplane::XPlaneConfig& cfg, std::vector<std::string> names,
             std::vector<std::string> texts)
      : names_(std::move(names)),
        values_(names_.size(), 0),
        state_(names_.size(), Freshness::unknown),
        link_(loop, cfg, *this),
        reporter_(loop, cfg) {
    std::vector<xplane::Subscription> subs;
    for (const auto& n : names_) subs.push_back({n, cfg.rate_hz});
    for (const auto& problem : link_.set_subscriptions(subs)) log::warning("X-Plane link: " + problem);
    if (cfg.web) web_.emplace(loop, *cfg.web, std::move(texts));
  }
  std::optional<std::string> start() {
    auto err = link_.start();
    reporter_.start();
    if (web_) web_->start();
    return err;
  }
  void stop() {
    if (web_) web_->stop();
    reporter_.stop();
    link_.stop();
  }

  void on_value(std::size_t slot, std::string_view, double value) override {
    if (slot >= values_.size()) return;
    values_[slot] = value;
    state_[slot] = Freshness::fresh;
  }
  void on_send_failing(bool failing, std::string_view what, std::string_view advice) override {
    reporter_.on_send_failing(failing, what, advice);
  }
  void on_link_state(bool live, std::string_view why) override {
    reporter_.on_link_state(live, why, link_);
    if (!live)
      for (auto& s : state_)
        if (s == Freshness::fresh) s = Freshness::stale;
  }

  std::string frame(const std::string& title, double t) const {
    std::string s = title + "   t = " + fixed(t, 1) + " s   (Ctrl-C stops)\n\nX-PLANE   " + reporter_.text() + "\n";
    if (web_) s += "WEB API   " + web_->state() + "\nAIRCRAFT  " + web_->aircraft() + "\n";
    s += "\n";
    TextTable table({{"SIM DATAREFS", TextTable::Align::left}, {"value"}});
    for (std::size_t i = 0; i < names_.size(); ++i)
      table.add({names_[i], value_text(i)});
    if (web_)
      for (std::size_t i = 0; i < web_->texts(); ++i) table.add({web_->name(i), web_->text(i)});
    if (table.empty()) s += "  the panel reads no dataref from X-Plane\n";
    else s += table.render();
    return s;
  }
  // Off a terminal, a line a second (as the demo's view): the link, then each dataref.
  std::string line(double t) const {
    std::string s = "t=" + fixed(t, 1) + " | X-PLANE " + reporter_.text();
    if (web_) s += " | WEB API " + web_->state() + " | AIRCRAFT " + web_->aircraft();
    for (std::size_t i = 0; i < names_.size(); ++i)
      s += " | " + names_[i] + " " + value_text(i);
    if (web_)
      for (std::size_t i = 0; i < web_->texts(); ++i) s += " | " + web_->name(i) + " " + web_->text(i);
    return s + "\n";
  }

 private:
  // "-" before the first value (never a 0 that looks like data), "80.0000 stale" after an outage.
  std::string value_text(std::size_t i) const {
    if (state_[i] == Freshness::unknown) return "-";
    return fixed(values_[i], 4) + (state_[i] == Freshness::stale ? " stale" : "");
  }

  std::vector<std::string> names_;
  std::vector<double> values_;
  std::vector<Freshness> state_;
  xplane::XPlaneLink link_;
  SimLinkReporter reporter_;
  std::optional<WebSide> web_;  // with sim.xplane.web
};

}  // namespace

int run_monitor_sim(const MonitorArgs& args) {
  Diagnostics diags;
  auto panel = config::load_panel(args.config, diags);
  boost::asio::io_context loop;
  std::unique_ptr<PanelRuntime> rt;
  bool invalid = false;
  std::optional<xplane::XPlaneConfig> cfg;
  if (panel) cfg = xplane::read_xplane_section(*panel, diags, &invalid);
  if (panel && !invalid) rt = PanelRuntime::build(*panel, loop, {}, diags);  // nothing is opened
  std::fputs(diags.format().c_str(), stderr);
  if (!rt) {
    std::fprintf(stderr, "%s: invalid (%s)\n", args.config.c_str(), count_of(diags.error_count(), "error").c_str());
    return 2;
  }
  log::set_panel(panel->panel);
  std::string title = "panelbridge monitor --sim";
  if (!cfg) {
    cfg.emplace();
    title += " (the panel has no sim: section: host: auto)";
  }
  auto names = rt->sim_datarefs();
  for (auto& n : rt->followed_datarefs()) names.push_back(std::move(n));
  std::vector<std::string> texts;
  for (auto& t : rt->sim_texts()) texts.push_back(std::move(t.name));
  rt.reset();

  SimMonitor monitor(loop, *cfg, std::move(names), std::move(texts));
  run_link_monitor(loop, monitor, "X-Plane link", title, args.duration);
  return 0;
}

}  // namespace pb::daemon
