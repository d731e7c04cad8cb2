#include "daemon/host/panel_host.hpp"

#include <cstdlib>
#include <filesystem>
#include <boost/asio/post.hpp>

#include <unistd.h>

#include <iostream>

#include "daemon/validate/check_warnings.hpp"
#include "daemon/validate/panel_check.hpp"
#include "daemon/service/log.hpp"
#include "daemon/validate/source_texts.hpp"
#include "daemon/console/web/web_console.hpp"
#include "links/mqtt/share_config.hpp"
#include "diag/plural.hpp"

namespace pb::daemon {

namespace {
drivers::Clock::duration seconds(double s) {
  return std::chrono::duration_cast<drivers::Clock::duration>(std::chrono::duration<double>(s));
}
// At start-up on a terminal, as `check` prints them (source line, caret, hint); the journal,
// a pipe, and a reload (a live view may be drawn: lines go through the log) get one line each.
void log_diagnostics(const Diagnostics& diags, bool at_start) {
  if (at_start && ::isatty(STDERR_FILENO) && !log::journal_active()) {
    SourceTexts texts;
    std::cerr << render_all(diags, texts, log::colour_active()) << std::flush;
    return;
  }
  // A diagnostic carries its own level word ("FILE:L:C: error: ..."): the log adds none.
  for (const auto& d : diags.items())
    log::write_diagnostic(d.severity == Severity::error ? log::Priority::err : log::Priority::warning, d.format());
}
}  // namespace

PanelHost::PanelHost(Options options) : options_(std::move(options)) {}

PanelHost::~PanelHost() { console_.reset(); }

PanelHost::Loaded PanelHost::load(Diagnostics& diags) {
  Loaded out;
  auto panel = config::load_panel(options_.config, diags);
  if (!panel) return out;
  if (options_.transform) options_.transform(*panel);
  log::set_panel(panel->panel);
  PanelRuntime::Options ro;
  ro.epoch = epoch_;
  ro.recorder = recorder_;
  ro.memory = memory_;
  auto checked = check_panel(*panel, loop_, diags, ro);
  out.xplane = checked.xplane;
  out.share = checked.share;
  out.runtime = std::move(checked.runtime);
  // With the console, the channels the panel does not name are read too (learn).
  if (out.runtime && options_.console && (options_.web || panel->web)) out.runtime->bind_every_channel();
  return out;
}

void PanelHost::connect_sim(const std::optional<xplane::XPlaneConfig>& cfg) {
  // The link survives a reload unless its settings changed; then it is replaced.
  const bool same = xplane_ && cfg && xplane_config_ && *cfg == *xplane_config_;
  if (!same) {
    if (xplane_) xplane_->stop();
    xplane_.reset();
    xplane_config_ = cfg;
    if (cfg) {
      // Attached before it starts: its first subscriptions are the panel's (or, for a panel
      // that reads nothing from the sim, the link's own heartbeat), never one then the other.
      xplane_ = std::make_unique<XPlaneBridge>(loop_, *cfg);
      xplane_->attach(*runtime_);
      if (auto err = xplane_->start()) log::error("X-Plane link: " + *err);
      return;
    }
  }
  if (xplane_) xplane_->attach(*runtime_);
}

void PanelHost::connect_share(const std::optional<mqtt::ShareConfig>& cfg, const std::string& panel) {
  // As the X-Plane link: kept across a reload unless its settings changed.
  if (!(share_ && cfg && share_->config() == *cfg)) {
    if (share_) share_->stop();
    share_.reset();
    if (!cfg) return;
    share_ = std::make_unique<ShareBridge>(loop_, *cfg, panel);
    share_->attach(*runtime_);
    if (auto err = share_->start()) log::error("share link: " + *err);
    return;
  }
  share_->attach(*runtime_);
}

std::string PanelHost::share_link_text() const { return share_ ? share_->state_text() : std::string(); }

int PanelHost::run() {
  if (options_.record)
    if (auto err = recorder_->open(*options_.record, true)) {
      log::error(*err);
      return 1;
    }
  recorder_->keep_in_memory(false);
  recorder_->set_error_handler([](const std::string& why) { log::warning(why); });
  // Until the file names its panel, the log says the instance name the unit gives it
  // (/etc/panelbridge/NAME.yaml), so a file refused at start is logged as "[NAME] ..." too.
  log::set_panel(std::filesystem::path(options_.config).stem().string());
  Diagnostics diags;
  auto loaded = load(diags);
  runtime_ = std::move(loaded.runtime);
  log_diagnostics(diags, true);
  if (!runtime_) {
    log::error(options_.config + ": invalid panel file, not started (" + count_of(diags.error_count(), "error") + ")");
    return 2;
  }
  runtime_->start();
  connect_sim(loaded.xplane);
  connect_share(loaded.share, runtime_->panel().panel);
  if (!start_console()) {
    runtime_->stop();
    return 1;
  }
  log::notice("panel " + runtime_->panel().panel + " running: " + status_line());
  notifier_.ready();
  wait_signals();
  arm_status();
  arm_watchdog();
  arm_view();
  if (options_.duration) {
    stop_timer_.expires_after(seconds(*options_.duration));
    stop_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) request_stop("--duration elapsed");
    });
  }
  loop_.run();
  recorder_->flush();
  return 0;
}

bool PanelHost::reload() {
  notifier_.reloading();
  log::notice("reloading " + options_.config);
  Diagnostics diags;
  auto loaded = load(diags);
  auto next = std::move(loaded.runtime);
  log_diagnostics(diags, false);
  bool ok = next != nullptr;
  if (!ok) {
    log::error(options_.config + ": invalid, keeping the running panel (" + count_of(diags.error_count(), "error") +
               ")");
  } else {
    if (xplane_) xplane_->detach();
    if (share_) share_->detach();
    auto positions = runtime_->handover();
    next->adopt_positions(positions);
    runtime_ = std::move(next);
    // The link first: the new runtime's first evaluation then has the sim's last values and
    // state, so gauges that read the sim stay where they are (no park, no 0, until a packet).
    connect_sim(loaded.xplane);
    connect_share(loaded.share, runtime_->panel().panel);
    runtime_->start();
    ++reloads_;
    log::notice("reloaded: " + status_line());
  }
  reconsider_console(ok);
  notifier_.ready();
  last_status_.clear();
  return ok;
}

void PanelHost::request_stop(const char* why) {
  if (stopping_) return;
  stopping_ = true;
  log::notice(std::string("stopping: ") + why);
  notifier_.stopping();
  if (console_) console_->stop();  // the pages see it go; tests end (the outputs slew to park next)
  if (xplane_) xplane_->stop();  // unsubscribes everything (RREF freq 0)
  if (share_) share_->stop();    // "offline" on its status topic, then DISCONNECT
  signals_.cancel();
  auto finish = [this] {
    if (runtime_) runtime_->finish_stop();
    recorder_->flush();
    // Timers and drivers are cancelled; let handlers finish, then leave the loop.
    loop_.stop();
  };
  if (!runtime_) return finish();
  // Every output slews to park at its own slew (within the panel's stop_within), the
  // off_when_parked ones are released; the loop keeps running meanwhile so drivers flush.
  runtime_->begin_stop(runtime_->panel().stop_within, [this, finish] { boost::asio::post(loop_, finish); });
}

void PanelHost::wait_signals() {
  signals_.async_wait([this](const boost::system::error_code& ec, int sig) {
    if (ec) return;
    if (sig == SIGHUP) {
      reload();
      wait_signals();
    } else {
      request_stop(sig == SIGTERM ? "SIGTERM" : "SIGINT");
    }
  });
}

std::string PanelHost::sim_link_text() const {
  return xplane_ ? xplane_->state_text() : "none (the panel has no sim: section)";
}

std::string PanelHost::status_line() const { return runtime_->status().line(sim_link_text(), share_link_text()); }

void PanelHost::arm_status() {
  // STATUS= follows the panel: checked once a second, sent only when it changed.
  recorder_->flush();  // a --record file follows the run (readable while it goes on)
  const auto line = status_line();
  if (line != last_status_) {
    notifier_.status(line);
    last_status_ = line;
  }
  status_timer_.expires_after(std::chrono::seconds(1));
  status_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec && !stopping_) arm_status();
  });
}

void PanelHost::arm_watchdog() {
  // The ping comes from the loop itself, so a stalled loop stops pinging and systemd acts.
  auto interval = notifier_.watchdog_interval();
  if (!interval) return;
  notifier_.watchdog_ping();
  watchdog_timer_.expires_after(*interval);
  watchdog_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec && !stopping_) arm_watchdog();
  });
}

void PanelHost::arm_view() {
  if (!options_.on_view) return;
  options_.on_view(*runtime_, sim_link_text());
  view_timer_.expires_after(seconds(options_.view_period));
  view_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec && !stopping_) arm_view();
  });
}

bool PanelHost::console_wanted(std::optional<WebConsoleOptions>& out) const {
  out.reset();
  // Off unless asked: no --web and no `web:` opens no socket.
  const auto& spec = runtime_->panel().web;
  if (!options_.console || (!options_.web && !spec)) return true;
  WebConsoleOptions o;
  if (spec) {
    o.host = spec->host;
    o.port = spec->port;
    o.token_file = spec->token_file;
    o.read_only = spec->read_only;
    o.test_idle = spec->test_idle;
  }
  if (options_.web) {
    std::string why;
    auto hp = config::parse_listen(*options_.web, &why);
    if (!hp) {
      log::error("--web " + why);
      return false;
    }
    std::tie(o.host, o.port) = *hp;
  }
  out = o;
  return true;
}

bool PanelHost::start_console() {
  std::optional<WebConsoleOptions> o;
  if (!console_wanted(o)) return false;
  if (!o) return true;
  console_ = std::make_unique<WebConsole>(*this, *o);
  if (auto err = console_->start()) {
    // The panel runs on without its console: the cockpit matters more than the page.
    log::error(*err + "; the panel runs without the web console");
    console_.reset();
  }
  return true;
}

void PanelHost::reconsider_console(bool reloaded) {
  std::optional<WebConsoleOptions> want;
  if (reloaded && !console_wanted(want)) return;  // --web does not change; never here
  const bool same = !reloaded || (console_ ? want && *want == console_->options() : !want);
  if (same) {
    if (console_) console_->after_reload(reloaded);
    return;
  }
  // Posted: this reload may come from the console's own save, still on its stack.
  boost::asio::post(loop_, [this, off = !want] {
    if (stopping_) return;
    if (console_) {
      log::notice("web console: the panel's web: settings changed, restarting the console");
      console_->stop();
      console_.reset();
    }
    if (off) return log::notice("web console: off (the panel has no web: section and no --web was given)");
    start_console();
  });
}

}  // namespace pb::daemon
