#!/usr/bin/env bash
# Long fuzzing runs: every libFuzzer target for SECONDS (default 600) each, one after another,
# each starting from the corpus the earlier runs grew (build-fuzz/corpus/NAME) and its seeds,
# then a table of the figures tests/fuzz/README.md records (executions, coverage edges,
# features, corpus size). A finding fails the run and leaves its input in build-fuzz/artifacts:
# make it a regression test (tests/fuzz/README.md says how).
#   bash scripts/fuzz-long.sh [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-600}
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
status=0
FUZZ_SECONDS="$seconds" FUZZ_NO_CAPS=1 bash "$root/scripts/run-fuzzers.sh" || status=$?

total=0
printf '\n%-18s %12s %8s %8s %8s %7s\n' target executions seconds edges features corpus
for log in "$build"/*.log; do
  name=$(basename "$log" .log)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  # The last status line: "#N DONE cov: E ft: F corp: C/..." (or the last "#N ... cov:" line).
  last=$(grep -E '^#[0-9]+.*cov: ' "$log" | tail -n 1 || true)
  edges=$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -n 1)
  printf '%-18s %12s %8s %8s %8s %7s\n' "$name" "${execs:-?}" "${secs:-?}" "${edges:-?}" "${ft:-?}" "${corp:-?}"
  total=$((total + ${execs:-0}))
done
printf '%-18s %12s\n' "all targets" "$total"
exit "$status"
