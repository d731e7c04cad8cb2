# Benchmarks (Google Benchmark). Output: build/bin/bench_engine. Run a Release build:
#   cmake -S . -B build-rel -G Ninja -DCMAKE_BUILD_TYPE=Release && cmake --build build-rel --target bench_engine
#   build-rel/bin/bench_engine
if(NOT PB_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)
pb_bench(NAME bench_engine SOURCES bench_engine.cpp LIBS pb_core benchmark::benchmark)
target_compile_definitions(bench_engine PRIVATE PB_SHARED_DIR="${PB_SHARED_DIR}")

# X-Plane link under load (a program printing a table, not Google Benchmark: it measures a
# thread's CPU and end-to-end latency over seconds). build/bin/bench_xplane
pb_bench(NAME bench_xplane SOURCES bench_xplane.cpp LIBS pb_fake_xplane)

# A whole panel under load (table-printing program). build/bin/bench_runtime [seconds] [rate] [channels]
pb_bench(NAME bench_runtime SOURCES bench_runtime.cpp LIBS pb_daemon)

# The whole X-Plane path (fake sim -> bridge -> bus -> engine -> sim outputs) under load, in one
# process. build/bin/bench_xplane_panel
pb_bench(NAME bench_xplane_panel SOURCES bench_xplane_panel.cpp LIBS pb_daemon pb_fake_xplane)

# The web console's CPU cost (the daemon process, with 0, 1 and 20 WebSocket clients against
# none). build-rel/bin/bench_web_console [seconds]
pb_bench(NAME bench_web_console SOURCES bench_web_console.cpp LIBS pb_web_test_client Threads::Threads)
target_include_directories(bench_web_console PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(bench_web_console PRIVATE PB_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PB_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(bench_web_console panelbridge)

# A whole home cockpit idling (issue 16): sim devices at their natural rates and 300 datarefs
# from the fake X-Plane. build/bin/bench_home_cockpit [seconds]
pb_bench(NAME bench_home_cockpit SOURCES bench_home_cockpit.cpp LIBS pb_daemon pb_fake_xplane)
# The mobiflight family's serial path against a bare loop on the same pty (table-printing
# program). build-rel/bin/bench_mobiflight [seconds]
pb_bench(NAME bench_mobiflight SOURCES bench_mobiflight.cpp LIBS pb_daemon util)
# The share link (issue 25): panel A's input -> mosquitto on loopback -> panel B's write, two
# runtimes on two loops, beside a bare libmosquitto pub/sub of the same traffic.
# build-rel/bin/bench_share [seconds] [datarefs] [rate_hz]
pb_bench(NAME bench_share SOURCES bench_share.cpp LIBS pb_daemon PkgConfig::LIBMOSQUITTO)
target_include_directories(bench_share PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/tests/links/mqtt)
target_compile_definitions(bench_share PRIVATE PB_BINARY_DIR="${CMAKE_BINARY_DIR}")
# A held command's round trip over the Web API beside UDP's CMND (issue 24).
# build/bin/bench_web_api [rounds]
pb_bench(NAME bench_web_api SOURCES bench_web_api.cpp LIBS pb_fake_web_api pb_xplane_web pb_xplane_udp)
