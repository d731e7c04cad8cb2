pb_daemon_module(NAME pb_cmd_monitor SOURCES monitor_command.cpp monitor_sim.cpp monitor_share.cpp live_loop.cpp LIBS pb_host pb_terminal)
