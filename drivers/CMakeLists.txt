# drivers: one static library per device family (pb_driver_<family>), each in its own folder
# with its own CMakeLists.txt. pb_drivers is the contract every family links.
add_library(pb_drivers STATIC driver.cpp fault_limiter.cpp tty_stream.cpp)
target_include_directories(pb_drivers PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pb_drivers PUBLIC pb_config pb_asio)
pb_add_subdirectories()
