// Command line: `panelbridge <command> [options]`. The only file that includes CLI11.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>

#include "daemon/cli/cli.hpp"
#include "daemon/commands/check/check_command.hpp"
#include "daemon/commands/demo/demo_command.hpp"
#include "daemon/commands/devices/devices_command.hpp"
#include "daemon/commands/eval/eval_command.hpp"
#include "daemon/commands/monitor/monitor_command.hpp"
#include "daemon/commands/run/run_command.hpp"
#include "daemon/commands/schema/schema_command.hpp"
#include "daemon/commands/udev_rules/udev_rules_command.hpp"
#include "diag/suggest.hpp"

namespace pb::daemon {

int cli_main(int argc, char** argv) {
  CLI::App app{"panelbridge: connects home-cockpit panels (HID, CAN, Modbus, GPIO, servos, MobiFlight boards) to X-Plane"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("panelbridge ") + PB_VERSION);

  EvalArgs eval;
  auto* e = app.add_subcommand("eval", "Evaluate the ANIM_* blocks of an OBJ8 file or snippet for given dataref values");
  e->add_option("--set", eval.sets, "NAME=VALUE (NAME is name or name[i]); repeatable");
  e->add_option("--values", eval.values_file, "JSON object of NAME: VALUE")->check(CLI::ExistingFile);
  e->add_flag("--json", eval.json, "Print one JSON object instead of a table");
  e->add_option("FILE", eval.file, "OBJ8 file or snippet, or - for stdin")->required();

  CheckArgs check;
  auto* c = app.add_subcommand("check", "Validate panel files without opening devices (exit 0 valid, 2 invalid)");
  c->add_option("FILE", check.files, "Panel YAML file(s)")->required();
  c->add_flag("--strict", check.strict, "Warnings are errors (exit 2)");
  c->add_option("--datarefs", check.datarefs, "X-Plane's Resources/plugins/DataRefs.txt: check every dataref against it");
  c->add_flag("--devices", check.devices, "Also open every device (writing nothing) and check each channel the panel names");

  RunArgs run;
  auto* r = app.add_subcommand("run", "Run a panel: devices, datarefs, animations, outputs (SIGHUP reloads, SIGTERM parks and stops)");
  r->add_option("--config,-c", run.config, "Panel YAML file")->required();
  r->add_option("--duration", run.duration, "Stop after SECONDS (as on SIGTERM)")->check(CLI::PositiveNumber);
  r->add_option("--record", run.record, "Record every output write of sim devices to FILE (JSON lines)");
  r->add_flag("--verbose,-v", run.verbose, "Log debug messages");
  r->add_option("--web", run.web, "Serve the web console on [ADDR:]PORT (default address 127.0.0.1; any other needs the token)");

  DemoArgs demo;
  auto* d = app.add_subcommand("demo", "Run the shipped demo panel on simulated devices with a live view");
  d->add_option("--duration", demo.duration, "Stop after SECONDS")->check(CLI::PositiveNumber);
  d->add_option("--config", demo.config, "Run your own panel FILE in the live view instead of the demo panel");
  d->add_option("--record", demo.record, "Record output writes to FILE (JSON lines)");
  d->add_option("--web", demo.web, "Serve the web console on [ADDR:]PORT (default address 127.0.0.1)");

  DevicesArgs devices;
  auto* dv = app.add_subcommand("devices", "List the devices panelbridge can see: HID, serial ports (Maestro, Modbus RTU), MobiFlight boards, I2C buses, CAN interfaces, GPIO chips");
  dv->add_flag("--channels", devices.channels, "List every channel of every device");

  MonitorArgs monitor;
  auto* m = app.add_subcommand("monitor", "Show a device's inputs (raw and calibrated, opening only that device), the datarefs X-Plane sends (the link alone), or what the share link carries, live");
  m->add_option("--config,-c", monitor.config, "Panel YAML file")->required();
  m->add_option("DEVICE", monitor.device, "Device name from the panel file");
  m->add_flag("--sim", monitor.sim, "Show the datarefs that come from the sim");
  m->add_flag("--share", monitor.share, "Show what the share link gives and takes (share: mqtt), beside the service");
  m->add_option("--duration", monitor.duration, "Stop after SECONDS")->check(CLI::PositiveNumber);

  SchemaArgs schema;
  auto* sc = app.add_subcommand("schema", "Print the panel file's JSON Schema (config/panel.schema.json), from the readers' key tables");
  sc->add_flag("--markdown", schema.markdown, "Print the key reference of README.md instead");

  UdevRulesArgs udev;
  auto* u = app.add_subcommand("udev-rules", "Print udev rules that give the service access to exactly this panel's devices");
  u->add_option("--config,-c", udev.config, "Panel YAML file")->required();
  u->add_option("--group", udev.group, "Group to grant (default panelbridge)");
  u->add_flag("--install", udev.install,
              "Write the rules to RULES_DIR/61-panelbridge-PANEL.rules (atomically), reload udev and re-trigger the "
              "panel's device subsystems (needs root)");
  u->add_option("--rules-dir", udev.rules_dir, "Where --install writes (default /etc/udev/rules.d)");

  // A misspelt command names itself and the nearest one (CLI11 alone says "A subcommand is
  // required", as if none had been given).
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; })) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      std::fprintf(stderr, "panelbridge: unknown command '%s'%s; the commands are: %s (panelbridge --help)\n", argv[1],
                   did_you_mean(argv[1], names).c_str(), list.c_str());
      return 1;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& err) {
    // --help and --version are ParseErrors too (exit 0); a bad command line is exit 1.
    return app.exit(err) == 0 ? 0 : 1;
  }
  if (e->parsed()) return run_eval(eval);
  if (c->parsed()) return run_check(check);
  if (r->parsed()) return run_run(run);
  if (d->parsed()) return run_demo(demo);
  if (dv->parsed()) return run_devices(devices);
  if (u->parsed()) return run_udev_rules(udev);
  if (sc->parsed()) return run_schema(schema);
  if (m->parsed()) {
    const int shown = int(monitor.device.has_value()) + int(monitor.sim) + int(monitor.share);
    if (shown == 0) {
      std::fputs("panelbridge monitor: name a DEVICE of the panel, or --sim, or --share\n", stderr);
      return 1;
    }
    if (shown > 1) {
      std::fputs("panelbridge monitor: name one of a DEVICE, --sim or --share (each opens only what it shows)\n", stderr);
      return 1;
    }
    return run_monitor(monitor);
  }
  return 1;
}

}  // namespace pb::daemon
