#pragma once
// The warnings of `check` (FILE:LINE:COL: warning: ..., exit 0 unless --strict): a panel that
// loads and builds but would not do what its author expects.
//   - an output whose datarefs nothing feeds: no input writes them and there is no sim:
//     section (the runtime parks it for ever);
//   - a command: input with no sim link (commands go to X-Plane); a held one (hold: true)
//     without the Web API (UDP fires it once);
//   - a switch or a command on an analog channel (it is on at any value but 0);
//   - output limits (or a calibration's device units) outside what the device can take (a
//     PCA9685 pulse not shorter than its period, a stepper past its range);
//   - an output bound to an input-only channel.
// The driver knowledge comes from Driver::traits() of the built (never started) runtime.
#include <string>
#include <vector>

#include "config/panel_config.hpp"
#include "daemon/runtime/panel_runtime.hpp"

namespace pb::daemon {

// `sim_link`: the panel has sim: xplane:; `web_api`: ... with web: (X-Plane's Web API).
void add_check_warnings(const config::PanelConfig& panel, const PanelRuntime& runtime, bool sim_link, bool web_api,
                        Diagnostics& diags);

// The datarefs an output's value is computed from (its dataref, or what moves its block's
// value), by name.
std::vector<std::string> output_dependencies(const config::PanelConfig& panel, const config::OutputSpec& out);

}  // namespace pb::daemon
