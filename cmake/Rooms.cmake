# Small helpers so each folder declares itself in a few lines and parallel work never edits
# one shared list.

# Adds every immediate subfolder of the current source dir that has a CMakeLists.txt.
function(pb_add_subdirectories)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
  list(SORT children)
  foreach(child IN LISTS children)
    get_filename_component(dir ${child} DIRECTORY)
    add_subdirectory(${dir})
  endforeach()
endfunction()

# pb_test(NAME name SOURCES a.cpp b.cpp LIBS libs... [LABELS l...] [GMOCK])
# One test executable; each gtest case becomes its own ctest test (discovered when ctest runs).
# With PB_UNIT_TESTS=OFF the target is still declared (a folder's add_dependencies and
# definitions on it keep working) but not built by `all`, and no ctest test is listed.
function(pb_test)
  cmake_parse_arguments(T "GMOCK" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(PB_UNIT_TESTS)
    add_executable(${T_NAME} ${T_SOURCES})
  else()
    add_executable(${T_NAME} EXCLUDE_FROM_ALL ${T_SOURCES})
  endif()
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_SOURCE_DIR}/tests)  # support/...
  if(T_GMOCK)
    target_link_libraries(${T_NAME} PRIVATE GTest::gmock)
  endif()
  target_compile_definitions(${T_NAME} PRIVATE
    PB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PB_SHARED_DIR="${PB_SHARED_DIR}"
    PB_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if(NOT PB_UNIT_TESTS)
    return()
  endif()
  gtest_discover_tests(${T_NAME} DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

# pb_driver_family(NAME sim SOURCES ... LIBS ...): the static library pb_driver_<name>, linked
# into the daemon automatically.
function(pb_driver_family)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_library(pb_driver_${F_NAME} STATIC ${F_SOURCES})
  target_link_libraries(pb_driver_${F_NAME} PUBLIC pb_drivers ${F_LIBS})
  set_property(GLOBAL APPEND PROPERTY PB_DRIVER_FAMILIES pb_driver_${F_NAME})
endfunction()

# The parts of a family below its driver, each a static library of its own so that its tests
# (and fuzz targets) link only it:
#   pb_driver_pure(NAME SOURCES ...)      no OS, no Asio, no YAML;
#   pb_driver_settings(NAME SOURCES ... LIBS ...)  the YAML settings (config::MapReader), on top
#                                         of the pure part in LIBS; still no I/O.
function(pb_driver_pure NAME)
  cmake_parse_arguments(F "" "" "SOURCES" ${ARGN})
  add_library(${NAME} STATIC ${F_SOURCES})
  target_include_directories(${NAME} PUBLIC ${CMAKE_SOURCE_DIR})
endfunction()

function(pb_driver_settings NAME)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${NAME} STATIC ${F_SOURCES})
  target_link_libraries(${NAME} PUBLIC ${F_LIBS} pb_config)
endfunction()
