#!/usr/bin/env bash
# Builds and runs every test. Steps (each must pass):
#   1. the normal build (./build): the daemon, the benchmarks, the kernel-VM and soak
#      programs; the unit and integration tests too only when step 3 is skipped;
#   2. the libFuzzer targets, 20 s each (clang-14, ./build-fuzz; FUZZ_SECONDS changes it);
#   3. the AddressSanitizer/UBSan build (./build-asan) and every test but the kernel-VM,
#      systemd, packaging and soak ones: the unit and integration tests run here, once
#      (skipped only if PB_SKIP_ASAN=1; then step 6 runs them in ./build);
#   4. the ThreadSanitizer build (./build-tsan) of the threaded drivers and their tests
#      (skipped only if PB_SKIP_TSAN=1);
#   5. the .deb: built with cpack, installed with dpkg -i, checked, removed and purged
#      (skipped only if PB_SKIP_DEB=1; it needs root);
#   6. every ctest test of ./build: the kernel-VM, systemd, package, install and soak tests
#      (and the unit and integration tests when step 3 was skipped). Its summary is printed last,
#      then the tests it skipped.
# Every tree it configures gets -DPB_WERROR=ON: warnings are errors here (a user's build only
# warns). PB_CI=1 is exported: a test whose prerequisite this script provides is missing (a
# package of scripts/packages.txt) fails instead of skipping; what only the machine can give
# (../shared beside the checkout, root allowed a network namespace) skips loudly
# (tests/support/skip_or_fail.hpp, tests/support/skip_or_fail.sh). After
# every test run, the tests it skipped are listed with their reasons and counted
# (scripts/skipped-tests.sh).
# Compiling the tests once, not in both trees, saves a quarter of the whole on 2 cores: the
# whole ran 77 min to the end of step 3 on CI's 2-core machine, with the limit at 90.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
JOBS=${JOBS:-$(nproc)}
export PB_CI=${PB_CI:-1}

step() { echo; echo "=== $* ($(date -u +%H:%M:%S))"; }

# The normal build is RelWithDebInfo at -O2 -g1 (CMakeLists.txt's default: the same objects as
# command 1's, reused here). The sanitizer build compiles at -O1, the level ASan is made for:
# 21.6 s -> 12.0 s for test_panel_runtime.cpp.
sanitizer_flags="-O1 -g1 -DNDEBUG"

# The unit and integration tests are built in ./build only when the sanitizer tree does not
# run them (PB_UNIT_TESTS, cmake/Rooms.cmake's pb_test).
unit_here=OFF
[ "${PB_SKIP_ASAN:-0}" != 1 ] || unit_here=ON

step "build"
bash "$root/scripts/build.sh" -DPB_WERROR=ON -DPB_BUILD_TESTS=ON -DPB_BUILD_BENCH=ON -DPB_UNIT_TESTS=$unit_here \
  -DPB_SYSTEM_TESTS=ON

step "fuzzers"
# Short runs in CI (every target, FUZZ_SECONDS each); scripts/fuzz-long.sh runs them long.
FUZZ_SECONDS=${FUZZ_SECONDS:-20} bash "$root/scripts/run-fuzzers.sh" -DPB_WERROR=ON

if [ "${PB_SKIP_ASAN:-0}" != 1 ]; then
  step "AddressSanitizer/UBSan build and tests"
  BUILD_DIR="$root/build-asan" bash "$root/scripts/build.sh" -DPB_WERROR=ON -DPB_SANITIZE=ON -DPB_BUILD_BENCH=OFF \
    -DPB_UNIT_TESTS=ON -DPB_SYSTEM_TESTS=OFF -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$sanitizer_flags"
  log=$(mktemp)
  if ! (cd "$root/build-asan" && ctest --output-on-failure -j "$JOBS" -LE 'kernel|package|systemd|install|soak') >"$log" 2>&1; then
    cat "$log"
    bash "$root/scripts/skipped-tests.sh" ctest "$root/build-asan" "$log"
    echo "ASan/UBSan tests failed" >&2
    exit 1
  fi
  grep -E '^[0-9]+% tests passed|^Total Test time' "$log"
  bash "$root/scripts/skipped-tests.sh" ctest "$root/build-asan" "$log"
fi

if [ "${PB_SKIP_TSAN:-0}" != 1 ]; then
  step "ThreadSanitizer build and the tests of what runs off the loop"
  # The Modbus bus workers, the stepper thread and the PCA9685's transfer worker are the
  # daemon's only threads besides the loop; their tests run here whole. No suppressions: a
  # report fails the step.
  tsan_tests=(test_modbus_driver_tcp test_modbus_driver_rtu test_stepper_driver test_i2c_worker test_pca9685_driver)
  cmake -S "$root" -B "$root/build-tsan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPB_WERROR=ON -DPB_TSAN=ON \
    -DPB_BUILD_BENCH=OFF -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$sanitizer_flags" >/dev/null
  cmake --build "$root/build-tsan" -j "$JOBS" --target "${tsan_tests[@]}"
  tsan_logs=()
  for t in "${tsan_tests[@]}"; do
    log=$(mktemp)
    tsan_logs+=("$log")
    # The whole output (no --gtest_brief): its [ RUN ] and [  SKIPPED ] lines name what skipped.
    if ! TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$root/build-tsan/tests/$t" >"$log" 2>&1; then
      cat "$log"
      echo "ThreadSanitizer: $t failed" >&2
      exit 1
    fi
    echo "$t: $(grep -E '^\[  PASSED  \]' "$log")"
  done
  bash "$root/scripts/skipped-tests.sh" gtest "$root/build-tsan" "${tsan_logs[@]}"
fi

if [ "${PB_SKIP_DEB:-0}" != 1 ]; then
  step "Debian package: build, install, check, remove"
  rm -rf "$root/build/deb"
  (cd "$root/build" && cpack -G DEB -B "$root/build/deb" >/dev/null)
  bash "$root/scripts/check-deb-install.sh" "$(ls "$root"/build/deb/panelbridge_*.deb | head -n 1)"
fi

step "ctest"
if [ "$unit_here" = OFF ]; then
  echo "The unit and integration tests ran in build-asan/ above (cd build-asan && ctest -L unit);"
  echo "build/ runs the kernel-VM, systemd, package, install and soak tests. To have every test in"
  echo "build/ as well: bash scripts/build.sh -DPB_UNIT_TESTS=ON, then ctest there."
fi
cd "$root/build"
log=$(mktemp)
status=0
ctest --output-on-failure -j "$JOBS" 2>&1 | tee "$log" || status=$?
bash "$root/scripts/skipped-tests.sh" ctest "$root/build" "$log"
exit "$status"
