#!/usr/bin/env bash
# The README's two Quick start commands, in one place (.ci/run calls `test`):
#   demo  install dependencies, build, run the demo panel on simulated devices for 15 s
#   test  install dependencies, build, run every test (ctest), the fuzzer and the sanitizer build
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
what=${1:-}
case "$what" in
  demo)
    bash "$root/scripts/install-deps.sh"
    bash "$root/scripts/build.sh"
    exec "$root/build/bin/panelbridge" demo --duration "${DEMO_SECONDS:-15}"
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
