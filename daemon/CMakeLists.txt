# daemon: the executable. pb_daemon holds every command (tests link it); main.cpp only calls it.
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
file(GLOB PB_DAEMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM PB_DAEMON_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(pb_daemon STATIC ${PB_DAEMON_SOURCES})
target_include_directories(pb_daemon PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(pb_daemon PRIVATE ${CLI11_INCLUDE_DIR})
target_compile_definitions(pb_daemon PRIVATE PB_VERSION="${PROJECT_VERSION}" PB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(pb_daemon PUBLIC pb_core pb_config pb_drivers pb_web nlohmann_json::nlohmann_json)
# sd_notify/sd_watchdog_enabled (sd_notify.cpp) and sd_journal_send (log.cpp).
target_link_libraries(pb_daemon PUBLIC PkgConfig::LIBSYSTEMD)
# Every driver family library found under drivers/ (pb_driver_*) is linked into the daemon.
get_property(_pb_families GLOBAL PROPERTY PB_DRIVER_FAMILIES)
target_link_libraries(pb_daemon PUBLIC ${_pb_families})

add_executable(panelbridge main.cpp)
target_link_libraries(panelbridge PRIVATE pb_daemon)
install(TARGETS panelbridge RUNTIME DESTINATION bin)
add_subdirectory(web)
