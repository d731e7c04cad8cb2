#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 in build-fuzz (-DPB_FUZZ=ON, no tests, no
# benchmarks), then runs each for FUZZ_SECONDS (default 60). Fails if any fuzzer finds a crash,
# a leak, a sanitizer report or a timeout; the input that did it is left in build-fuzz/artifacts.
#
# Adding a fuzz target: one pb_fuzz_target(NAME x ...) line in tests/fuzz/CMakeLists.txt; every
# build-fuzz/fuzz/pb_fuzz_* is run. Optionally one line "x <seed folder>" in SEEDS below (the
# folder may be absent; libFuzzer reads it recursively and never writes to it), and optionally
# "x SECONDS" in TIMES to run it for less than FUZZ_SECONDS (CI's time budget; FUZZ_NO_CAPS=1,
# as scripts/fuzz-long.sh sets, runs every target the full FUZZ_SECONDS). Arguments go to cmake's
# configure (scripts/run-tests.sh gives -DPB_WERROR=ON).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
seconds=${FUZZ_SECONDS:-60}
shared=${PB_SHARED_DIR:-$(cd "$root/.." && pwd)/shared}

SEEDS=(
  "obj8_parser $shared/corpus/obj8"
  "panel_loader $root/tests/config/fixtures"
  "datarefs_txt $root/tests/config/fixtures/datarefs"
  "web_console $root/tests/fuzz/seeds/web_console"
  "hid_descriptor $root/tests/fuzz/seeds/hid_descriptor"
  "mobiflight_lines $root/tests/fuzz/seeds/mobiflight_lines"
)
# The targets of issue 17 share 90 s of CI time; FUZZ_SECONDS (scripts/fuzz-long.sh style runs)
# caps them too.
TIMES=(
  "panel_loader 30"
  "xplane_packets 30"
  "datarefs_txt 30"
)

instrument="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer"
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -G Ninja \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPB_FUZZ=ON -DPB_BUILD_TESTS=OFF -DPB_BUILD_BENCH=OFF \
  -DPB_SHARED_DIR="$shared" \
  -DCMAKE_CXX_FLAGS="$instrument" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" "$@" >/dev/null
cmake --build "$build" --target pb_fuzzers -j "${JOBS:-$(nproc)}"

seconds_of() {
  local entry n t
  for entry in "${TIMES[@]}"; do
    read -r n t <<<"$entry"
    if [ "$n" = "$1" ]; then
      if [ "$t" -lt "$seconds" ] && [ "${FUZZ_NO_CAPS:-0}" != 1 ]; then echo "$t"; else echo "$seconds"; fi
      return
    fi
  done
  echo "$seconds"
}

seeds_of() {
  local entry n dir
  for entry in "${SEEDS[@]}"; do
    read -r n dir <<<"$entry"
    if [ "$n" = "$1" ]; then echo "$dir"; return; fi
  done
}

failed=()
ran=0
for exe in "$build"/fuzz/pb_fuzz_*; do
  [ -x "$exe" ] || continue
  name=${exe##*/pb_fuzz_}
  seeds=$(seeds_of "$name")
  corpus="$build/corpus/$name"
  artifacts="$build/artifacts/$name/"
  mkdir -p "$corpus" "$artifacts"
  dirs=("$corpus")
  if [ -n "$seeds" ] && [ -d "$seeds" ]; then
    dirs+=("$seeds")
  elif [ -n "$seeds" ]; then
    echo "run-fuzzers: $name: seed folder '$seeds' absent; starting from its own corpus only" >&2
  fi
  run_for=$(seconds_of "$name")
  echo "== fuzzing $name for ${run_for}s"
  log="$build/$name.log"
  ran=$((ran + 1))
  if UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 "$exe" \
      -max_total_time="$run_for" -timeout=10 -rss_limit_mb=2048 -max_len="${FUZZ_MAX_LEN:-65536}" -print_final_stats=1 \
      -artifact_prefix="$artifacts" "${dirs[@]}" >"$log" 2>&1; then
    grep -E '^stat::number_of_executed_units|^Done' "$log" || true
  else
    tail -n 40 "$log" >&2
    echo "run-fuzzers: $name FAILED (log: $log, input: $artifacts)" >&2
    failed+=("$name")
  fi
done

if [ "$ran" -eq 0 ]; then
  echo "run-fuzzers: no fuzz targets were built in $build/fuzz" >&2
  exit 1
fi
if [ ${#failed[@]} -gt 0 ]; then
  echo "run-fuzzers: failed: ${failed[*]}" >&2
  exit 1
fi
echo "run-fuzzers: all $ran fuzzer(s) ran (up to ${seconds}s each) without findings"
