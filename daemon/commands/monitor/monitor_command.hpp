#pragma once
// `panelbridge monitor`: one device's inputs, what X-Plane sends, or what the share link carries, live. The command line (daemon/cli) fills these
// arguments; the function returns the process exit code.
#include <optional>
#include <string>

namespace pb::daemon {

struct MonitorArgs {
  std::string config;
  std::optional<std::string> device;  // show this device's channels
  bool sim = false;                   // show the datarefs that come from the sim
  bool share = false;                 // show what the share link gives and takes
  std::optional<double> duration;
};
int run_monitor(const MonitorArgs& args);

}  // namespace pb::daemon
