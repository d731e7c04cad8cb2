# The X-Plane link's state in words: plain values and a fake clock (seconds as doubles).
pb_test(NAME test_sim_link_watch SOURCES test_sim_link_watch.cpp LIBS pb_daemon)
pb_test(NAME test_watchdog_stall SOURCES test_watchdog_stall.cpp LIBS pb_host LABELS integration TIMEOUT 180)
