#!/usr/bin/env bash
# Lists the tests a run skipped, each with the reason it gave, and counts them; scripts/run-tests.sh
# calls it after every test run, so the CI log names every test that did not run.
#   skipped-tests.sh ctest BUILD_DIR CTEST_OUTPUT   after `ctest` in BUILD_DIR whose output was
#       saved in CTEST_OUTPUT: the names from its summary ("The following tests did not run:",
#       "(Skipped)"), the reasons from BUILD_DIR/Testing/Temporary/LastTest.log
#   skipped-tests.sh gtest LABEL LOG...             gtest programs' own output (run directly, as
#       the ThreadSanitizer stage does): every "[  SKIPPED ] NAME (N ms)" with what it said
# The reason is what follows gtest's "FILE:LINE: Skipped" line (a GTEST_SKIP's message), or
# else the last lines the test printed (a script's exit 77 message). Prints
# "skipped in LABEL: N" first; always exits 0.
set -euo pipefail

# stdin: one test's output; stdout: its reason.
reason() {
  awk '
    capturing && /^\[/ { capturing = 0 }
    capturing { if ($0 !~ /^[[:space:]]*$/) reason[++r] = $0; next }
    /: Skipped$/ { capturing = 1; r = 0; next }
    $0 !~ /^[[:space:]]*$/ && $0 !~ /^\[/ && $0 !~ /^(Running main\(\)|Note: Google Test filter)/ { tail[++t] = $0 }
    END {
      if (r > 0) { for (i = 1; i <= r; ++i) print reason[i] }
      else if (t == 0) print "(it printed no reason)"
      else { for (i = (t > 5 ? t - 4 : 1); i <= t; ++i) print tail[i] }
    }'
}

case "${1:-}" in
  ctest)
    dir=$2 log=$3
    names=()
    mapfile -t names < <(sed -n '/^The following tests did not run:/,/^$/s/^[[:space:]]*[0-9]* - \(.*\) (Skipped)$/\1/p' "$log")
    echo "skipped in $dir: ${#names[@]}"
    [ -f "$dir/Testing/Temporary/LastTest.log" ] || { [ ${#names[@]} -eq 0 ] || echo "  (no $dir/Testing/Temporary/LastTest.log: the names only)"; }
    for name in "${names[@]}"; do
      echo "  $name"
      awk -v name="$name" '
        /^[0-9]+\/[0-9]+ Testing: / { cur = substr($0, index($0, " Testing: ") + 10); out = 0; next }
        cur == name && /^Output:$/ { out = 1; getline; next }
        out && /^<end of output>$/ { out = 0; next }
        out && cur == name { print }
      ' "$dir/Testing/Temporary/LastTest.log" | reason | sed 's/^/      /'
    done
    ;;
  gtest)
    label=$2
    shift 2
    report=$(awk '
      /^\[ RUN      \] / { n = 0; capturing = 0; next }
      /^\[  SKIPPED \] [^ ]+ \([0-9]+ ms\)$/ {
        print "  " $4
        if (n == 0) print "      (it printed no reason)"
        for (i = 1; i <= n; ++i) print "      " line[i]
        n = 0; capturing = 0; next
      }
      /^\[/ { capturing = 0; next }
      /: Skipped$/ { capturing = 1; n = 0; next }
      capturing && $0 !~ /^[[:space:]]*$/ { line[++n] = $0 }
    ' "$@")
    count=$(printf '%s\n' "$report" | grep -c '^  [^ ]' || true)
    echo "skipped in $label: $count"
    [ -z "$report" ] || printf '%s\n' "$report"
    ;;
  *)
    echo "usage: $0 ctest BUILD_DIR CTEST_OUTPUT | gtest LABEL LOG..." >&2
    exit 2
    ;;
esac
