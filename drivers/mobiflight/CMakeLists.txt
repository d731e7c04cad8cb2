# mobiflight: Arduino boards running the MobiFlight firmware, over their USB serial port.
# The framing, the command set and the config text are pure (pb_mobiflight_protocol: no I/O,
# no Asio, no YAML) so their tests and the fuzz target link only them.
pb_driver_pure(pb_mobiflight_protocol SOURCES cmd_messenger.cpp protocol.cpp board_config.cpp)

# The settings also hold the channel names and the output commands.
pb_driver_settings(pb_mobiflight_settings
  SOURCES mobiflight_settings.cpp board_channels.cpp output_commands.cpp
  LIBS pb_mobiflight_protocol)

# The driver family: the serial port and the handshake in the Asio loop.
pb_driver_family(NAME mobiflight
  SOURCES board_session.cpp session_pool.cpp mobiflight_driver.cpp board_probe.cpp
  LIBS pb_mobiflight_settings)

# The sim twin: a board in process, on a pty's master side, speaking the firmware's protocol
# (tests and benchmarks; not linked into the daemon).
add_library(pb_mobiflight_twin STATIC twin/board_twin.cpp)
# pb_asio: its Asio must be compiled as the rest is (BOOST_ASIO_SEPARATE_COMPILATION); without
# it a Debug build linked two different Asios and crashed in the twin's first async_wait.
target_link_libraries(pb_mobiflight_twin PUBLIC pb_mobiflight_protocol util pb_asio)
target_include_directories(pb_mobiflight_twin PUBLIC ${CMAKE_SOURCE_DIR})
