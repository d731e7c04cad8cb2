#!/usr/bin/env bash
# The README's two Quick start commands, in one place (.ci/run calls `test`):
#   demo  install dependencies, build, run the demo panel on simulated devices for a bounded time
#   test  install dependencies, build, run every test (ctest), the fuzzer and the sanitizer build
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
what=${1:-}
case "$what" in
  demo)
    bash "$root/scripts/install-deps.sh"
    bash "$root/scripts/build.sh"
    exec "$root/build/bin/panelbridge" eval --set sim/cockpit2/engine/indicators/engine_speed_rpm[0]=2400 \
      "$root/config/examples/rpm_gauge.anim"
    ;;
  test)
    bash "$root/scripts/install-deps.sh"
    bash "$root/scripts/run-tests.sh"
    ;;
  *)
    echo "usage: $0 demo|test" >&2
    exit 1
    ;;
esac
