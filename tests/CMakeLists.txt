find_package(GTest REQUIRED)
include(GoogleTest)
# Test folders mirror the rooms: tests/core/..., tests/config, tests/drivers/..., tests/daemon,
# tests/integration; each has its own CMakeLists.txt calling pb_test().
# pb_bench(NAME n SOURCES ... LIBS ...): a benchmark program (a table printer or Google
# Benchmark), built only with PB_BUILD_BENCH, into build/bin.
function(pb_bench)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT PB_BUILD_BENCH)
    return()
  endif()
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS})
  target_include_directories(${B_NAME} PRIVATE ${CMAKE_SOURCE_DIR}/tests)  # support/...
  set_target_properties(${B_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()
pb_add_subdirectories()
