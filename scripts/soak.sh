#!/usr/bin/env bash
# An hour of faults: the daemon as a real process on a panel of every family this machine hosts
# without hardware (sim devices with every fault kind, a real libmodbus server, the fake
# X-Plane), reloaded every 10 s (every fifth file broken), X-Plane restarted every 30 s, the
# Modbus server killed and restarted every 45 s; judged on memory, fds, threads, the watchdog
# and the recorded outputs (tests/soak/soak_panel.cpp says how). Prints a table; exit 1 if any
# figure fails. ctest runs five minutes of it (soak.five_minutes).
#   bash scripts/soak.sh [SECONDS]        (default 3600)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-3600}
build=${BUILD_DIR:-$root/build}
if [ ! -f "$build/build.ninja" ]; then
  bash "$root/scripts/build.sh" -DPB_BUILD_TESTS=ON
fi
cmake --build "$build" --target soak_panel panelbridge >/dev/null
exec "$build/bin/soak_panel" --seconds "$seconds" --panelbridge "$build/bin/panelbridge"
