#!/usr/bin/env bash
# Builds and runs every test. Steps (each must pass):
#   1. the normal build (./build);
#   2. the libFuzzer targets, 60 s each (clang-14, ./build-fuzz);
#   3. the AddressSanitizer/UBSan build (./build-asan) and its tests, but the kernel-VM and
#      packaging ones (skipped only if PB_SKIP_ASAN=1);
#   4. the .deb: built with cpack, installed with dpkg -i, checked, removed and purged
#      (skipped only if PB_SKIP_DEB=1; it needs root);
#   5. every ctest test of ./build, the kernel-VM tests included. Its summary is printed last.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
JOBS=${JOBS:-$(nproc)}

step() { echo; echo "=== $* ($(date -u +%H:%M:%S))"; }

step "build"
bash "$root/scripts/build.sh" -DPB_BUILD_TESTS=ON -DPB_BUILD_BENCH=ON

step "fuzzers"
bash "$root/scripts/run-fuzzers.sh"

if [ "${PB_SKIP_ASAN:-0}" != 1 ]; then
  step "AddressSanitizer/UBSan build and tests"
  BUILD_DIR="$root/build-asan" bash "$root/scripts/build.sh" -DPB_SANITIZE=ON -DPB_BUILD_BENCH=OFF
  log=$(mktemp)
  if ! (cd "$root/build-asan" && ctest --output-on-failure -j "$JOBS" -LE 'kernel|package|systemd|install') >"$log" 2>&1; then
    cat "$log"
    echo "ASan/UBSan tests failed" >&2
    exit 1
  fi
  tail -n 3 "$log"
fi

if [ "${PB_SKIP_DEB:-0}" != 1 ]; then
  step "Debian package: build, install, check, remove"
  rm -rf "$root/build/deb"
  (cd "$root/build" && cpack -G DEB -B "$root/build/deb" >/dev/null)
  bash "$root/scripts/check-deb-install.sh" "$(ls "$root"/build/deb/panelbridge_*.deb | head -n 1)"
fi

step "ctest"
cd "$root/build"
ctest --output-on-failure -j "$JOBS"
