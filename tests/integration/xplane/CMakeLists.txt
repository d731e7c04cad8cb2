# The X-Plane link through the whole daemon (issue 5): the real binary and an in-process host
# against the fake X-Plane (tests/drivers/xplane) on 127.0.0.1.
pb_test(NAME test_xplane_panel_run SOURCES test_xplane_panel_run.cpp
        LIBS pb_fake_xplane pb_recording_check nlohmann_json::nlohmann_json LABELS integration TIMEOUT 180)
# The panel's own values reach X-Plane at every boundary (issue 13): late X-Plane, restart, reload.
pb_test(NAME test_xplane_panel_sync SOURCES test_xplane_panel_sync.cpp
        LIBS pb_fake_xplane pb_recording_check nlohmann_json::nlohmann_json LABELS integration TIMEOUT 180)
pb_test(NAME test_xplane_panel_check SOURCES test_xplane_panel_check.cpp
        LIBS pb_fake_xplane nlohmann_json::nlohmann_json LABELS integration TIMEOUT 180)
pb_test(NAME test_xplane_panel_host SOURCES test_xplane_panel_host.cpp
        LIBS pb_daemon pb_fake_xplane nlohmann_json::nlohmann_json LABELS integration TIMEOUT 180)
foreach(t test_xplane_panel_run test_xplane_panel_sync test_xplane_panel_check test_xplane_panel_host)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
endforeach()
add_dependencies(test_xplane_panel_run panelbridge)
add_dependencies(test_xplane_panel_sync panelbridge)
add_dependencies(test_xplane_panel_check panelbridge)
# The link as a newcomer sees it: what the log says it waits for, monitor --sim (issue 14).
pb_test(NAME test_sim_link_visible SOURCES test_sim_link_visible.cpp
        LIBS pb_fake_xplane nlohmann_json::nlohmann_json LABELS integration TIMEOUT 180)
target_include_directories(test_sim_link_visible PRIVATE ${CMAKE_SOURCE_DIR}/tests)
add_dependencies(test_sim_link_visible panelbridge)
# Resources over 50 reloads (issue 17): the process's fds and threads do not grow.
pb_test(NAME test_reload_resources SOURCES test_reload_resources.cpp LIBS pb_fake_xplane pb_modbus_test_support LABELS integration TIMEOUT 300)
target_include_directories(test_reload_resources PRIVATE ${CMAKE_SOURCE_DIR}/tests)
add_dependencies(test_reload_resources panelbridge)
# The X-Plane fast path allocates nothing (issue 16): socket read to device write.
pb_test(NAME test_xplane_no_allocation SOURCES test_xplane_no_allocation.cpp LIBS pb_daemon pb_fake_xplane
        LABELS integration TIMEOUT 120)
# The Web API transport through the real binary (issue 24): held commands, texts, the aircraft.
pb_test(NAME test_web_api_panel SOURCES test_web_api_panel.cpp
        LIBS pb_fake_xplane pb_fake_web_api pb_recording_check nlohmann_json::nlohmann_json LABELS integration TIMEOUT 240)
target_include_directories(test_web_api_panel PRIVATE ${CMAKE_SOURCE_DIR}/tests)
add_dependencies(test_web_api_panel panelbridge)
