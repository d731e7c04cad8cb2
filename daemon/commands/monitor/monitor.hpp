#pragma once
// `panelbridge monitor`: the pieces its two modes share with their tests.
#include <string>

#include "config/panel_config.hpp"
#include "daemon/commands/monitor/monitor_command.hpp"
#include "daemon/runtime/panel_runtime.hpp"

namespace pb::daemon {

// The panel cut down to one device: that device, the inputs that read only it; no outputs, no
// sim section. What `monitor DEVICE` runs, so nothing else is opened.
void keep_only_device(config::PanelConfig& panel, const std::string& device);
// One frame of `monitor DEVICE`: its inputs raw and calibrated ("-" before the first sample),
// and the outputs bound to it (which monitor does not drive). `full` is the uncut panel.
std::string render_monitor_device(const RuntimeView& view, const config::PanelConfig& full, const std::string& device,
                                  double t);
// `monitor --sim`: the X-Plane link alone (no device is opened) and the datarefs the panel
// reads from the sim, live.
int run_monitor_sim(const MonitorArgs& args);
// `monitor --share`: the share link alone, watching what the panel gives and takes.
int run_monitor_share(const MonitorArgs& args);

}  // namespace pb::daemon
