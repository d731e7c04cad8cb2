pb_daemon_module(NAME pb_cmd_devices SOURCES devices_command.cpp LIBS pb_families)
