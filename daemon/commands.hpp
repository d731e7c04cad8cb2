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

}  // namespace pb::daemon
