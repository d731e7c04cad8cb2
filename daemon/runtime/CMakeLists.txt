# One running panel: devices -> inputs -> bus -> engine -> outputs -> devices, on the loop.
pb_daemon_module(NAME pb_runtime
  SOURCES panel_runtime.cpp runtime_build.cpp runtime_outputs.cpp runtime_commands.cpp runtime_aircraft.cpp runtime_view.cpp text_outputs.cpp console_state.cpp
  LIBS pb_families pb_service pb_core pb_config pb_mqtt_wire nlohmann_json::nlohmann_json)
