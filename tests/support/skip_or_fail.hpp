#pragma once
// A test whose prerequisite is missing here (a package of scripts/packages.txt, ../shared beside
// the checkout, root for a network namespace, /dev/full) skips and says which:
//   if (files.empty()) PB_SKIP_OR_FAIL("no corpus at " << PB_SHARED_DIR << "/corpus/obj8");
// In CI (PB_CI=1, exported by scripts/run-tests.sh) every such prerequisite is there: .ci/run
// installs every package, puts ../shared beside the checkout and runs as root. There the same
// message fails the test, so a test never stops running in CI unnoticed. Use it only for what
// CI provides; a test that does not apply to the machine it runs on (journald running, say)
// keeps GTEST_SKIP. The shell and Python tests have the same rule in tests/support/skip_or_fail.sh.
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
