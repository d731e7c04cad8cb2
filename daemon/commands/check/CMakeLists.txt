pb_daemon_module(NAME pb_cmd_check SOURCES check_command.cpp check_devices.cpp check_share.cpp LIBS pb_validate pb_mqtt)
