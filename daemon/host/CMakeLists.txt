# The process around a runtime: loop, signals, reload, sd_notify, the sim link (it outlives
# reloads) and the web console it owns.
pb_daemon_module(NAME pb_host
  SOURCES panel_host.cpp xplane_bridge.cpp share_bridge.cpp sim_link_reporter.cpp sim_link_watch.cpp
  LIBS pb_runtime pb_validate pb_service pb_console_web pb_xplane_udp pb_xplane_web pb_mqtt)
