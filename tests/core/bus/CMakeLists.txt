pb_test(NAME test_dataref_bus SOURCES test_dataref_bus.cpp LIBS pb_core)
pb_test(NAME test_freshness SOURCES test_freshness.cpp LIBS pb_core)
pb_test(NAME test_dataref_readers SOURCES test_dataref_readers.cpp LIBS pb_core)
