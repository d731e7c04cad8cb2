# can: SocketCAN devices. The signal codec, frame layouts and the CANaerospace profile are pure
# (pb_can_codec: no sockets, no Asio, no YAML) so their tests link only them.
pb_driver_pure(pb_can_codec SOURCES signal_codec.cpp frame_codec.cpp canaerospace.cpp)
pb_driver_settings(pb_can_settings SOURCES can_settings.cpp LIBS pb_can_codec)

# The driver family: the raw socket in the Asio loop.
pb_driver_family(NAME can
  SOURCES can_socket.cpp can_driver.cpp
  LIBS pb_can_settings)
