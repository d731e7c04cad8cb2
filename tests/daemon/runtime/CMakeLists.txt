pb_test(NAME test_panel_runtime SOURCES test_panel_runtime.cpp test_runtime_boundaries.cpp
        LIBS pb_daemon pb_recording_check)
