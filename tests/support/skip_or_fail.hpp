#pragma once
// A test whose prerequisite is missing here skips and says which. Two kinds:
// - PB_SKIP_OR_FAIL: what .ci/run provides itself (a package of scripts/packages.txt, which it
//   installs; /dev/full). In CI (PB_CI=1, exported by scripts/run-tests.sh) the same message
//   fails the test, so a test never stops running in CI unnoticed:
//     if (!exe) PB_SKIP_OR_FAIL("chromium is not installed (apt-get install chromium)");
// - PB_SKIP_LOUDLY: what the machine gives or not, which no script of ours can install:
//   ../shared beside the checkout (the OBJ8 corpus, the MobiFlight firmware's source), root with
//   the right to make a network namespace or drop privileges. These skip everywhere, CI too,
//   and scripts/skipped-tests.sh lists each with its reason in the CI log: failing them would
//   stop every landing on a fact of the CI machine, not of the code.
//     if (files.empty()) PB_SKIP_LOUDLY("no corpus at " << PB_SHARED_DIR << "/corpus/obj8");
// A test that does not apply to the machine it runs on (journald running, say) keeps GTEST_SKIP.
// The shell and Python tests have the first rule in tests/support/skip_or_fail.sh.
// The argument is streamed (`<<` between parts) and only evaluated when the test skips. Like
// GTEST_SKIP and FAIL, it returns from the function it is in (a test body, SetUp, or a void helper).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string_view>

namespace pb::test {

// PB_CI=1 in the environment: a missing prerequisite is a failure, not a skip.
inline bool in_ci() {
  const char* v = std::getenv("PB_CI");
  return v != nullptr && std::string_view(v) == "1";
}

}  // namespace pb::test

#define PB_SKIP_OR_FAIL(...)                                                                        \
  do {                                                                                              \
    if (::pb::test::in_ci())                                                                        \
      GTEST_FAIL() << __VA_ARGS__                                                                   \
                   << "\n(PB_CI=1: CI provides this prerequisite, so its absence fails the test "  \
                      "instead of skipping it; tests/support/skip_or_fail.hpp)";                   \
    else                                                                                            \
      GTEST_SKIP() << __VA_ARGS__;                                                                  \
  } while (false)

#define PB_SKIP_LOUDLY(...)                                                                       \
  GTEST_SKIP() << __VA_ARGS__                                                                     \
               << "\n(this machine does not provide it, in CI neither: skipped and listed by "    \
                  "scripts/skipped-tests.sh; tests/support/skip_or_fail.hpp)"
