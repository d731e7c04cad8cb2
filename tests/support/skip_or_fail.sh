#!/bin/sh
# usage: skip_or_fail.sh COMMAND [ARGS...]
# Runs a ctest test that is not a gtest program (a shell or Python check) and passes on its exit
# status. Exit 77 is its "a tool or package is missing here" (ctest's SKIP_RETURN_CODE: skipped),
# except in CI (PB_CI=1, exported by scripts/run-tests.sh), where .ci/run installs every package
# of scripts/packages.txt: there 77 becomes 1, a failure with the test's own message. The same
# rule as tests/support/skip_or_fail.hpp (PB_SKIP_OR_FAIL) for the gtest programs.
[ $# -ge 1 ] || { echo "usage: skip_or_fail.sh COMMAND [ARGS...]" >&2; exit 2; }
"$@"
status=$?
if [ "$status" -eq 77 ] && [ "${PB_CI:-0}" = 1 ]; then
  echo "(PB_CI=1: CI provides this prerequisite, so its absence fails the test instead of skipping it; tests/support/skip_or_fail.sh)"
  exit 1
fi
exit "$status"
