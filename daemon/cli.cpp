// Command line: `panelbridge <command> [options]`. The only file that includes CLI11.
#include <CLI/CLI.hpp>

#include "daemon/cli.hpp"
#include "daemon/commands.hpp"

namespace pb::daemon {

int cli_main(int argc, char** argv) {
  CLI::App app{"panelbridge: connects home-cockpit panels (HID, CAN, Modbus, GPIO, servos) to X-Plane"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("panelbridge ") + PB_VERSION);

  EvalArgs eval;
  auto* e = app.add_subcommand("eval", "Evaluate the ANIM_* blocks of an OBJ8 file or snippet for given dataref values");
  e->add_option("--set", eval.sets, "NAME=VALUE (NAME is name or name[i]); repeatable");
  e->add_option("--values", eval.values_file, "JSON object of NAME: VALUE")->check(CLI::ExistingFile);
  e->add_flag("--json", eval.json, "Print one JSON object instead of a table");
  e->add_option("FILE", eval.file, "OBJ8 file or snippet, or - for stdin")->required();
  e->callback([&] { throw CLI::Success(); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success&) {
  } catch (const CLI::ParseError& err) {
    return app.exit(err) == 0 ? 0 : 1;
  }
  if (e->parsed()) return run_eval(eval);
  return 1;
}

}  // namespace pb::daemon
