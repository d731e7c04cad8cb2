# The pure MobiFlight parts against text written out by hand (from the firmware's source), the
# settings' messages, and the driver against the sim twin: a board simulated in process on a
# pseudo-terminal's master side (a real tty: termios raw mode, EIO on unplug, "DTR" on open).
pb_test(NAME test_mobiflight_cmd_messenger SOURCES test_cmd_messenger.cpp LIBS pb_mobiflight_protocol)
pb_test(NAME test_mobiflight_protocol SOURCES test_protocol.cpp LIBS pb_mobiflight_protocol)
pb_test(NAME test_mobiflight_board_config SOURCES test_board_config.cpp LIBS pb_mobiflight_protocol)
pb_test(NAME test_mobiflight_settings SOURCES test_mobiflight_settings.cpp LIBS pb_mobiflight_settings)
pb_test(NAME test_mobiflight_board_channels SOURCES test_board_channels.cpp LIBS pb_mobiflight_settings)
pb_test(NAME test_mobiflight_output_commands SOURCES test_output_commands.cpp LIBS pb_mobiflight_settings)
pb_test(NAME test_mobiflight_driver SOURCES test_mobiflight_driver.cpp LIBS pb_driver_mobiflight pb_mobiflight_twin)
pb_test(NAME test_mobiflight_board_probe SOURCES test_board_probe.cpp LIBS pb_driver_mobiflight pb_mobiflight_twin)
