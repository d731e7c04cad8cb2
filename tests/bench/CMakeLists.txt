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
