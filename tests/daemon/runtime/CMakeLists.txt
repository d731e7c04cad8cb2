pb_test(NAME test_panel_runtime SOURCES test_panel_runtime.cpp test_runtime_boundaries.cpp
        LIBS pb_daemon pb_recording_check)
# The web console's view of the runtime: every channel bound, learn's counts and pick.
pb_test(NAME test_runtime_console SOURCES test_runtime_console.cpp LIBS pb_daemon pb_recording_check)
# Replaces operator new for the whole program: a program of its own.
pb_test(NAME test_runtime_no_allocation SOURCES test_runtime_no_allocation.cpp LIBS pb_daemon pb_recording_check)
pb_test(NAME test_text_outputs SOURCES test_text_outputs.cpp LIBS pb_daemon pb_recording_check)
# aircraft: the animations that change with the loaded aircraft (issue 24).
pb_test(NAME test_runtime_aircraft SOURCES test_runtime_aircraft.cpp LIBS pb_daemon pb_recording_check)
