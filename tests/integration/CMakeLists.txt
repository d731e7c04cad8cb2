pb_test(NAME test_run_e2e SOURCES test_run_e2e.cpp LIBS nlohmann_json::nlohmann_json pb_recording_check LABELS integration TIMEOUT 180)
target_include_directories(test_run_e2e PRIVATE ${CMAKE_SOURCE_DIR}/tests)
add_dependencies(test_run_e2e panelbridge)
add_subdirectory(xplane)
