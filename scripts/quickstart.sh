#!/usr/bin/env bash
# The README's two Quick start commands, in one place (.ci/run calls `test`):
#   demo  install what the daemon needs ([build] of packages.txt), build only the panelbridge
#         executable (no tests, no benchmarks), run the demo panel on simulated devices for
#         DEMO_SECONDS (15)
#   test  install everything (every section of packages.txt), build all, run every test
#         (ctest, the fuzzers, the sanitizer build, the .deb)
# Each step prints its number, what it does and how long it took.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
what=${1:-}
start=$(date +%s)
step_start=$start
step_name=""
steps=0
step_no=0

# step "what": closes the previous step (its time), announces the next one.
step() {
  local now
  now=$(date +%s)
  [ -z "$step_name" ] || echo "=== done: $step_name in $((now - step_start)) s"
  step_no=$((step_no + 1))
  step_name=$1
  step_start=$now
  echo "=== [$step_no/$steps] $1 (at $((now - start)) s)"
}
finish() {
  local now
  now=$(date +%s)
  echo "=== done: $step_name in $((now - step_start)) s; $what: $((now - start)) s in all"
}

case "$what" in
  demo)
    steps=3
    step "install the Debian packages the daemon needs (scripts/packages.txt [build])"
    bash "$root/scripts/install-deps.sh" build
    step "build build/bin/panelbridge (only this target: no tests, no benchmarks)"
    build=${BUILD_DIR:-$root/build}
    if [ ! -f "$build/CMakeCache.txt" ]; then
      # A fresh tree: tests and benchmarks off, so configuring needs no test libraries, and no
      # -DPB_WERROR (a user's build warns, never fails on a warning; CI's does). A tree that
      # `test` configured keeps its settings; only the one target is built either way.
      cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo} \
        -DPB_BUILD_TESTS=OFF -DPB_BUILD_BENCH=OFF
    fi
    cmake --build "$build" --target panelbridge -j "${JOBS:-$(nproc)}"
    step "run the demo panel for ${DEMO_SECONDS:-15} s (panelbridge demo)"
    set +e
    "$build/bin/panelbridge" demo --duration "${DEMO_SECONDS:-15}"
    rc=$?
    set -e
    finish
    exit $rc
    ;;
  test)
    steps=2
    step "install every Debian package of scripts/packages.txt (build and test)"
    bash "$root/scripts/install-deps.sh" all
    step "build everything and run every test (scripts/run-tests.sh)"
    bash "$root/scripts/run-tests.sh"
    finish
    ;;
  *)
    echo "usage: $0 demo|test" >&2
    exit 1
    ;;
esac
