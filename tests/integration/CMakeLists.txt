pb_test(NAME test_run_e2e SOURCES test_run_e2e.cpp LIBS nlohmann_json::nlohmann_json pb_recording_check LABELS integration TIMEOUT 180)
target_include_directories(test_run_e2e PRIVATE ${CMAKE_SOURCE_DIR}/tests)
add_dependencies(test_run_e2e panelbridge)
# The boundaries of issue 13 through the binary: sim devices, and Modbus TCP against libmodbus'
# own server in the test process.
pb_test(NAME test_run_boundaries SOURCES test_run_boundaries.cpp
  LIBS nlohmann_json::nlohmann_json pb_recording_check pb_modbus_test_support LABELS integration TIMEOUT 240)
add_dependencies(test_run_boundaries panelbridge)
add_subdirectory(xplane)
# A MobiFlight board (its sim twin on a pty) under `panelbridge run` and `panelbridge monitor`.
pb_test(NAME test_mobiflight_panel SOURCES test_mobiflight_panel.cpp LIBS pb_mobiflight_twin LABELS integration TIMEOUT 180)
add_dependencies(test_mobiflight_panel panelbridge)
add_subdirectory(share)
