// `panelbridge monitor --config FILE [DEVICE] [--sim]`: one device's channels (raw and
// calibrated, for calibration) or the sim's datarefs, live.
#include <unistd.h>

#include <cstdio>

#include "daemon/commands.hpp"
#include "daemon/panel_host.hpp"
#include "drivers/mobiflight/mobiflight_driver.hpp"

namespace pb::daemon {

namespace {
std::string row(const std::string& label, double a, double b, bool two) {
  char buf[256];
  if (two) std::snprintf(buf, sizeof buf, "  %-48s %12.4f %12.4f\n", label.c_str(), a, b);
  else std::snprintf(buf, sizeof buf, "  %-60s %12.4f\n", label.c_str(), a);
  return buf;
}
}  // namespace

std::string render_monitor(const RuntimeView& v, const MonitorArgs& args) {
  std::string s;
  if (args.sim) {
    s += "SIM DATAREFS                                                         value\n";
    for (const auto& r : v.datarefs) s += row(r.label, r.a, 0, false);
  }
  if (args.device) {
    s += "DEVICE " + *args.device + "                                        raw   calibrated\n";
    for (const auto& r : v.devices)
      if (r.label == *args.device) s += "  state: " + r.state + "\n";
    for (const auto& r : v.inputs)
      if (r.label.rfind(*args.device + "/", 0) == 0) s += row(r.label, r.a, r.b, true);
    for (const auto& r : v.outputs) {
      if (r.label.find("-> " + *args.device + "/") == std::string::npos) continue;
      // A text output: what the display shows.
      if (!r.state.empty() && r.state.front() == '"') s += "  " + r.label + "  " + r.state + "\n";
      else s += row(r.label, r.a, r.b, true);
    }
  }
  return s;
}

int run_monitor(const MonitorArgs& args) {
  const bool tty = isatty(STDOUT_FILENO) != 0;
  double last = -1;
  PanelHost host({args.config, args.duration, std::nullopt,
                  [&](const PanelRuntime& rt) {
                    const double t = rt.now();
                    if (!tty && last >= 0 && t - last < 1.0) return;
                    last = t;
                    if (tty) std::fputs("\x1b[H\x1b[J", stdout);
                    std::string text = render_monitor(rt.view(), args);
                    // A MobiFlight board: who it is, what it holds.
                    if (args.device)
                      if (auto* mf = dynamic_cast<const mobiflight::MobiFlightDriver*>(rt.device(*args.device)))
                        text += "  board: " + (mf->board_summary().empty() ? std::string("(not answered yet)") : mf->board_summary()) + "\n";
                    std::fputs(text.c_str(), stdout);
                    std::fflush(stdout);
                  },
                  0.1});
  return host.run();
}

}  // namespace pb::daemon
