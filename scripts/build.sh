#!/usr/bin/env bash
# Configures and builds into ./build (or $BUILD_DIR). Extra arguments go to cmake's configure.
# The developers' build: warnings are errors (-DPB_WERROR=ON) unless an argument gives
# PB_WERROR itself (-DPB_WERROR=OFF).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
werror=(-DPB_WERROR=ON)
for arg in "$@"; do
  case "$arg" in -DPB_WERROR=* | -DPB_WERROR:*) werror=() ;; esac
done
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo} "${werror[@]}" "$@"
cmake --build "$build" -j "${JOBS:-$(nproc)}"
