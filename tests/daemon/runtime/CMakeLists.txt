pb_test(NAME test_panel_runtime SOURCES test_panel_runtime.cpp LIBS pb_daemon)
