// `panelbridge monitor --config FILE DEVICE`: one device's input channels, raw and calibrated
// (for calibration), live. Only that device is opened: the panel is cut down to it and the
// inputs that read only it (no outputs, no sim link), so monitoring a throttle while the
// service runs the rest of the cockpit touches nothing else. `--sim` is monitor_sim.cpp.
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "config/yaml_reader.hpp"
#include "daemon/commands/monitor/monitor_command.hpp"
#include "daemon/commands/monitor/monitor.hpp"
#include "daemon/host/panel_host.hpp"
#include "daemon/console/terminal/screen_log.hpp"
#include "daemon/console/terminal/text_table.hpp"
#include "diag/plural.hpp"
#include "drivers/mobiflight/mobiflight_driver.hpp"

namespace pb::daemon {

namespace {

std::vector<const config::ChannelRef*> refs_of(const config::InputSpec& in) {
  std::vector<const config::ChannelRef*> out;
  for (const auto& r : in.from) out.push_back(&r);
  for (const auto* r : {&in.encoder.a, &in.encoder.b, &in.encoder.up, &in.encoder.down})
    if (*r) out.push_back(&**r);
  return out;
}

bool reads_only(const config::InputSpec& in, const std::string& device) {
  const auto refs = refs_of(in);
  return !refs.empty() && std::all_of(refs.begin(), refs.end(), [&](auto* r) { return r->device == device; });
}

}  // namespace

void keep_only_device(config::PanelConfig& panel, const std::string& device) {
  std::erase_if(panel.devices, [&](const config::DeviceSpec& d) { return d.name != device; });
  std::erase_if(panel.inputs, [&](const config::InputSpec& in) { return !reads_only(in, device); });
  panel.outputs.clear();
  panel.text_outputs.clear();
  panel.xplane.reset();
}

std::string render_monitor_device(const RuntimeView& v, const config::PanelConfig& full, const std::string& device,
                                  double t) {
  std::string s = "panelbridge monitor " + device + "   t = " + fixed(t, 1) + " s   (Ctrl-C stops)\n\nDEVICE  " +
                  device;
  for (const auto& d : v.devices)
    if (d.label == device) s += ": " + d.state;
  s += "\n\n";
  // The dataref each input writes, from the panel (same order as the runtime's inputs).
  std::size_t i = 0;
  TextTable with_to({{"INPUTS", TextTable::Align::left}, {"raw"}, {"calibrated"}, {"to", TextTable::Align::left}});
  for (const auto& in : full.inputs) {
    if (!reads_only(in, device) || i >= v.inputs.size()) continue;
    const auto& r = v.inputs[i++];
    const bool none = r.state == "unknown";
    with_to.add({r.label, none ? "-" : fixed(r.a, 2), none ? "-" : fixed(r.b, 4) + (r.state == "stale" ? " stale" : ""),
                 in.to.empty() ? "command " + in.command : in.to});
  }
  if (!with_to.empty()) s += with_to.render();
  else s += "  no input of the panel reads " + device + "\n";
  std::vector<std::string> outs;
  for (const auto& o : full.outputs)
    if (o.to.device == device) outs.push_back(o.to.channel + " <- " + o.from_text);
  for (const auto& o : full.text_outputs)
    if (o.to.device == device) outs.push_back(o.to.channel + " <- text " + o.label.substr(0, o.label.rfind(" -> ")));
  if (!outs.empty()) {
    s += "\nOUTPUTS (written by `run`, not by monitor: " + count_of(outs.size(), "output") + ")\n";
    for (const auto& o : outs) s += "  " + o + "\n";
  }
  return s;
}

int run_monitor(const MonitorArgs& args) {
  if (args.sim) return run_monitor_sim(args);
  if (args.share) return run_monitor_share(args);
  Diagnostics diags;
  const auto panel = config::load_panel(args.config, diags);
  if (!panel) {
    std::fputs(diags.format().c_str(), stderr);
    std::fprintf(stderr, "%s: invalid (%s)\n", args.config.c_str(), count_of(diags.error_count(), "error").c_str());
    return 2;
  }
  const std::string device = *args.device;
  if (!panel->device(device)) {
    std::vector<std::string> names;
    for (const auto& d : panel->devices) names.push_back(d.name);
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    std::fprintf(stderr, "panelbridge monitor: %s has no device '%s'%s; its devices: %s\n", args.config.c_str(),
                 device.c_str(), config::did_you_mean(device, names).c_str(), list.empty() ? "none" : list.c_str());
    return 2;
  }
  const bool tty = isatty(STDOUT_FILENO) != 0;
  ScreenLog log(tty && ScreenLog::wanted_for_stdout());
  double last = -1;
  auto frame = [&](const PanelRuntime& rt) {
    return render_monitor_device(rt.view(), *panel, device, rt.now()) + log.render();
  };
  PanelHost host({args.config, args.duration, std::nullopt,
                  [&](const PanelRuntime& rt, const std::string&) {
                    const double t = rt.now();
                    if (!tty && last >= 0 && t - last < 1.0) return;
                    last = t;
                    if (tty) std::fputs("\x1b[H\x1b[J", stdout);
                    std::string text = frame(rt);
                    // A MobiFlight board: who it is, what it holds.
                    if (auto* mf = dynamic_cast<const mobiflight::MobiFlightDriver*>(rt.device(device)))
                      text += "  board: " + (mf->board_summary().empty() ? std::string("(not answered yet)") : mf->board_summary()) + "\n";
                    std::fputs(text.c_str(), stdout);
                    std::fflush(stdout);
                  },
                  0.1, std::nullopt, false, [&](config::PanelConfig& p) { keep_only_device(p, device); }});
  const int rc = host.run();
  if (rc == 0 && host.runtime() && tty) {
    std::fputs("\x1b[H\x1b[J", stdout);
    std::fputs(frame(*host.runtime()).c_str(), stdout);
  }
  return rc;
}

}  // namespace pb::daemon
