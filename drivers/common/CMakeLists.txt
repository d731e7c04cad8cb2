# The driver contract and what every family shares: Driver/DriverEvents (driver.hpp), the
# fault limiter, the raw serial port (tty_stream). Asio itself is compiled once, in pb_asio
# (asio_impl.cpp here, declared in cmake/Dependencies.cmake).
add_library(pb_drivers STATIC driver.cpp device_lifecycle.cpp fault_limiter.cpp tty_stream.cpp)
target_include_directories(pb_drivers PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pb_drivers PUBLIC pb_config pb_asio)
