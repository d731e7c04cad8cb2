# tests/support: helpers the tests share. recording_check is the checker of the output
# guarantee, run on the recording of every end-to-end test.
add_library(pb_recording_check STATIC recording_check.cpp)
target_include_directories(pb_recording_check PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(pb_recording_check PUBLIC nlohmann_json::nlohmann_json)
pb_test(NAME test_recording_check SOURCES test_recording_check.cpp LIBS pb_recording_check)
