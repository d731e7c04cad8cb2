cmake_minimum_required(VERSION 3.25)
# RelWithDebInfo (the default build) with line tables only (-g1): stack traces, gdb and perf keep
# file:line, and compiling takes a quarter less time than with full -g (test_panel_runtime.cpp:
# 9.1 s -> 6.8 s). Set before project() writes the compiler's default into the cache, so both
# Quick start commands build the same objects (command 2 reuses command 1's); a caller's own
# -DCMAKE_CXX_FLAGS_RELWITHDEBINFO=... wins.
if(NOT DEFINED CACHE{CMAKE_CXX_FLAGS_RELWITHDEBINFO})
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "Flags used by the CXX compiler during RELWITHDEBINFO builds.")
endif()
project(panelbridge VERSION 0.1.0 LANGUAGES CXX)

# Each room is a static library (or several) its tests link; arrows point one way:
#   daemon -> links, drivers -> config -> core      (core includes nothing of the others)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(PB_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(PB_TSAN "Build with ThreadSanitizer (scripts/run-tests.sh runs the threaded drivers' tests in it)" OFF)
option(PB_BUILD_TESTS "Build the tests" ON)
option(PB_BUILD_BENCH "Build the benchmarks" ON)
# OFF: the gtest executables (pb_test) and the browser test are left out of `all` and out of
# ctest; the kernel-VM, systemd, package, install and soak tests stay. scripts/run-tests.sh
# configures its normal tree so whenever the sanitizer tree runs those tests: they are
# compiled once, not twice (command 2 on 2 cores: 69 min before, 50 min after).
option(PB_UNIT_TESTS "Build and list the unit and integration tests (pb_test)" ON)
# OFF: the programs of the kernel-VM tests and the soak are not built (the sanitizer tree does
# not run them: a guest's ASan build would only be slower).
option(PB_SYSTEM_TESTS "Build and list the kernel-VM and soak tests" ON)
option(PB_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# Warnings are always on; they are errors only where someone is there to fix them: CI
# (scripts/run-tests.sh passes -DPB_WERROR=ON to every tree it configures) and developers
# (scripts/build.sh passes it unless given PB_WERROR). A user's build (quickstart.sh demo, or
# any CMAKE_BUILD_TYPE with another compiler version) warns and builds.
option(PB_WERROR "Warnings are errors (CI and developers)" OFF)

add_compile_options(-Wall -Wextra)
if(PB_WERROR)
  add_compile_options(-Werror)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # g++ 12 at -O3 reports std::string appends as overlapping memcpy (GCC bug 105329, a false
    # positive inside libstdc++); it stays a warning, every other warning stays an error.
    add_compile_options(-Wno-error=restrict)
  endif()
endif()
if(PB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  if(PB_WERROR AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # The sanitizers' instrumentation defeats g++ 12's flow analysis: copying a default
    # std::optional<std::string> is reported "may be used uninitialized" (false positive, seen
    # in libstdc++'s basic_string). Only in this build it stays a warning; the normal build,
    # which CI also runs, keeps it an error.
    add_compile_options(-Wno-error=maybe-uninitialized)
  endif()
endif()

if(PB_TSAN)
  if(PB_SANITIZE)
    message(FATAL_ERROR "PB_TSAN=ON and PB_SANITIZE=ON exclude each other (ThreadSanitizer cannot run "
                        "with AddressSanitizer): configure them in two build folders (build-tsan, build-asan).")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  # Asio orders a handler's memory with std::atomic_thread_fence, which ThreadSanitizer does
  # not model (g++: -Wtsan, "not supported"); without the fences the handoff is the
  # scheduler's mutex, which TSan sees. Every TU (asio_impl.cpp too) gets the same setting.
  add_compile_definitions(BOOST_ASIO_DISABLE_FENCED_BLOCK)
  if(PB_WERROR AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-error=maybe-uninitialized)  # the same false positive as under ASan
  endif()
endif()

find_package(PkgConfig REQUIRED)
include(cmake/Dependencies.cmake)
include(cmake/Rooms.cmake)

# ../shared beside the checkout holds the test corpora (read in place, never copied).
get_filename_component(_pb_shared_default "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)
set(PB_SHARED_DIR "${_pb_shared_default}" CACHE PATH "The shared/ folder with corpus/obj8")

add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(drivers)
add_subdirectory(links)
add_subdirectory(daemon)
add_subdirectory(systemd)
include(cmake/Packaging.cmake)

if(PB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Fuzz targets live in tests/fuzz; scripts/run-fuzzers.sh builds them without the tests.
if(PB_FUZZ AND NOT PB_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
