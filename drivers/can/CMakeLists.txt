# can: SocketCAN devices. The signal codec, frame layouts and the CANaerospace profile are pure
# (pb_can_codec: no sockets, no Asio, no YAML) so their tests link only them.
add_library(pb_can_codec STATIC
  signal_codec.cpp
  frame_codec.cpp
  canaerospace.cpp)
target_include_directories(pb_can_codec PUBLIC ${CMAKE_SOURCE_DIR})

# The YAML settings (config::MapReader); still no I/O.
add_library(pb_can_settings STATIC can_settings.cpp)
target_link_libraries(pb_can_settings PUBLIC pb_can_codec pb_config)

# The driver family: the raw socket in the Asio loop.
pb_driver_family(NAME can
  SOURCES can_socket.cpp can_driver.cpp
  LIBS pb_can_settings)
