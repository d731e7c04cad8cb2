#pragma once
// Asks serial ports whether a MobiFlight board is behind them, for `panelbridge devices`:
// identity (kGetInfo) and the config it holds (kGetConfig), nothing written, no trigger.
//
// A board another program has open is never touched: a port some process holds (found in
// /proc/PID/fd, as far as this user may look) or whose lock another panelbridge holds is
// reported as in use and not opened (opening a Mega's port resets it, and reading it would
// steal the other program's bytes). A port nobody holds is opened, which resets a Mega: the
// probe waits for its boot message like the driver does. All ports are asked at once.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "drivers/mobiflight/board_config.hpp"
#include "drivers/mobiflight/board_session.hpp"
#include "drivers/mobiflight/protocol.hpp"

namespace pb::mobiflight {

struct ProbedPort {
  std::string port;
  std::optional<BoardInfo> info;
  std::optional<BoardConfig> config;
  std::string problem;  // why there is no answer ("in use by pid 812 (panelbridge)", "no answer ...")
};

std::vector<ProbedPort> probe_ports(const std::vector<std::string>& ports, SessionTiming timing = {});

// The first process (other than this one) with `path` open: "pid 812 (panelbridge)", or "".
std::string port_holder(const std::string& path);

}  // namespace pb::mobiflight
