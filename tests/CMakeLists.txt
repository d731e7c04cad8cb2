find_package(GTest REQUIRED)
include(GoogleTest)
# Test folders mirror the rooms: tests/core/..., tests/config, tests/drivers/..., tests/daemon,
# tests/integration; each has its own CMakeLists.txt calling pb_test().
pb_add_subdirectories()
