#!/usr/bin/env bash
# Builds and runs every test. Steps (each must pass):
#   1. the normal build and ctest (all labels, the kernel VM tests included);
#   2. the libFuzzer targets for 60 s each (clang-14);
#   3. the AddressSanitizer/UBSan build of the unit tests (skipped only if PB_SKIP_ASAN=1).
# ctest's summary is printed last.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
JOBS=${JOBS:-$(nproc)}
summary=$(mktemp)

bash "$root/scripts/build.sh"

if [ -x "$root/scripts/run-fuzzers.sh" ]; then
  bash "$root/scripts/run-fuzzers.sh"
fi

if [ "${PB_SKIP_ASAN:-0}" != 1 ]; then
  BUILD_DIR="$root/build-asan" bash "$root/scripts/build.sh" -DPB_SANITIZE=ON -DPB_BUILD_BENCH=OFF
  (cd "$root/build-asan" && ctest --output-on-failure -j "$JOBS" -LE kernel) >"$summary.asan" 2>&1 || {
    cat "$summary.asan"; echo "ASan/UBSan tests failed" >&2; exit 1; }
  tail -n 3 "$summary.asan"
fi

cd "$root/build"
ctest --output-on-failure -j "$JOBS"
