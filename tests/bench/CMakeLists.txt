# Benchmarks (Google Benchmark). Output: build/bin/bench_engine. Run a Release build:
#   cmake -S . -B build-rel -G Ninja -DCMAKE_BUILD_TYPE=Release && cmake --build build-rel --target bench_engine
#   build-rel/bin/bench_engine
if(NOT PB_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE pb_core benchmark::benchmark)
target_compile_definitions(bench_engine PRIVATE PB_SHARED_DIR="${PB_SHARED_DIR}")
set_target_properties(bench_engine PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# X-Plane link under load (a program printing a table, not Google Benchmark: it measures a
# thread's CPU and end-to-end latency over seconds). build/bin/bench_xplane
add_executable(bench_xplane bench_xplane.cpp)
target_link_libraries(bench_xplane PRIVATE pb_fake_xplane)
set_target_properties(bench_xplane PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# A whole panel under load (table-printing program). build/bin/bench_runtime [seconds] [rate] [channels]
add_executable(bench_runtime bench_runtime.cpp)
target_link_libraries(bench_runtime PRIVATE pb_daemon)
set_target_properties(bench_runtime PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The whole X-Plane path (fake sim -> bridge -> bus -> engine -> sim outputs) under load, in one
# process. build/bin/bench_xplane_panel
add_executable(bench_xplane_panel bench_xplane_panel.cpp)
target_link_libraries(bench_xplane_panel PRIVATE pb_daemon pb_fake_xplane)
set_target_properties(bench_xplane_panel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The web console's CPU cost (the daemon process, with 0, 1 and 20 WebSocket clients against
# none). build-rel/bin/bench_web_console [seconds]
add_executable(bench_web_console bench_web_console.cpp)
target_link_libraries(bench_web_console PRIVATE pb_web_test_client Threads::Threads)
target_include_directories(bench_web_console PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(bench_web_console PRIVATE PB_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PB_BINARY_DIR="${CMAKE_BINARY_DIR}")
set_target_properties(bench_web_console PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(bench_web_console panelbridge)

# A whole home cockpit idling (issue 16): sim devices at their natural rates and 300 datarefs
# from the fake X-Plane. build/bin/bench_home_cockpit [seconds]
add_executable(bench_home_cockpit bench_home_cockpit.cpp)
target_link_libraries(bench_home_cockpit PRIVATE pb_daemon pb_fake_xplane)
set_target_properties(bench_home_cockpit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The mobiflight family's serial path against a bare loop on the same pty (table-printing
# program). build-rel/bin/bench_mobiflight [seconds]
add_executable(bench_mobiflight bench_mobiflight.cpp)
target_link_libraries(bench_mobiflight PRIVATE pb_daemon util)
set_target_properties(bench_mobiflight PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The share link (issue 25): panel A's input -> mosquitto on loopback -> panel B's write, two
# runtimes on two loops, beside a bare libmosquitto pub/sub of the same traffic.
# build-rel/bin/bench_share [seconds] [datarefs] [rate_hz]
add_executable(bench_share bench_share.cpp)
target_link_libraries(bench_share PRIVATE pb_daemon PkgConfig::LIBMOSQUITTO)
target_include_directories(bench_share PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/tests/links/mqtt)
set_target_properties(bench_share PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_definitions(bench_share PRIVATE PB_BINARY_DIR="${CMAKE_BINARY_DIR}")
# A held command's round trip over the Web API beside UDP's CMND (issue 24).
# build/bin/bench_web_api [rounds]
add_executable(bench_web_api bench_web_api.cpp)
target_link_libraries(bench_web_api PRIVATE pb_fake_web_api pb_xplane_web pb_xplane_udp)
set_target_properties(bench_web_api PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
