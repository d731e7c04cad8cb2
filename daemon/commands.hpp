#pragma once
// The subcommands of the one executable. cli.cpp parses argv (CLI11, in that file only) into
// these plain structs; each command lives in its own file and returns the process exit code.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pb::daemon {

struct EvalArgs {
  std::vector<std::string> sets;     // NAME=VALUE
  std::optional<std::string> values_file;
  bool json = false;
  std::string file;                  // OBJ8 file or snippet; "-" = stdin
};
int run_eval(const EvalArgs& args);

struct CheckArgs {
  std::vector<std::string> files;    // panel files
  bool strict = false;               // warnings are errors
  std::optional<std::string> datarefs;  // X-Plane's DataRefs.txt (wins over sim.xplane.datarefs)
  bool devices = false;              // also open the devices and check the named channels
};
int run_check(const CheckArgs& args);

struct RunArgs {
  std::string config;                // panel file
  std::optional<double> duration;    // seconds; stop (as on SIGTERM) after this long
  std::optional<std::string> record; // JSON lines of every sim output write
  bool verbose = false;
  std::optional<std::string> web;    // [ADDR:]PORT of the web console
};
int run_run(const RunArgs& args);

struct DemoArgs {
  std::optional<double> duration;
  std::optional<std::string> config;  // default: the shipped demo panel
  std::optional<std::string> record;
  std::optional<std::string> web;     // [ADDR:]PORT of the web console
};
int run_demo(const DemoArgs& args);

struct DevicesArgs {
  bool channels = false;  // list every channel of every device
};
int run_devices(const DevicesArgs& args);

struct MonitorArgs {
  std::string config;
  std::optional<std::string> device;  // show this device's channels
  bool sim = false;                   // show the datarefs that come from the sim
  std::optional<double> duration;
};
int run_monitor(const MonitorArgs& args);

struct SchemaArgs {
  bool markdown = false;  // the README's key reference instead of the JSON Schema
};
int run_schema(const SchemaArgs& args);

struct UdevRulesArgs {
  std::string config;
  std::string group = "panelbridge";  // the service's group (systemd/panelbridge.sysusers)
  bool install = false;               // write RULES_DIR/61-panelbridge-PANEL.rules, reload udev
  std::string rules_dir = "/etc/udev/rules.d";
};
int run_udev_rules(const UdevRulesArgs& args);

}  // namespace pb::daemon
