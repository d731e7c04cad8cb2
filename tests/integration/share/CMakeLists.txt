# Two `panelbridge run` processes sharing datarefs through a real mosquitto (the broker harness
# of tests/links/mqtt).
pb_test(NAME test_share_panels SOURCES test_share_panels.cpp
  LIBS nlohmann_json::nlohmann_json pb_recording_check LABELS integration TIMEOUT 240)
target_include_directories(test_share_panels PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/tests/links/mqtt)
add_dependencies(test_share_panels panelbridge)
