# maestro: Pololu Maestro servo controllers. The serial command bytes and the USB request table
# are pure (pb_maestro_protocol: no I/O, no Asio, no YAML) so their tests link only them.
add_library(pb_maestro_protocol STATIC protocol.cpp usb_requests.cpp)
target_include_directories(pb_maestro_protocol PUBLIC ${CMAKE_SOURCE_DIR})

# The YAML settings (config::MapReader); still no I/O.
add_library(pb_maestro_settings STATIC maestro_settings.cpp)
target_link_libraries(pb_maestro_settings PUBLIC pb_maestro_protocol pb_config)

# The driver family: the serial port in the Asio loop, or libusb control transfers.
pb_driver_family(NAME maestro
  SOURCES serial_link.cpp usb_link.cpp maestro_driver.cpp
  LIBS pb_maestro_settings PkgConfig::LIBUSB)
