pb_daemon_module(NAME pb_cmd_schema SOURCES schema_command.cpp panel_schema.cpp LIBS pb_families pb_xplane_udp pb_mqtt)
