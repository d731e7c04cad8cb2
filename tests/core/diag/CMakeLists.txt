pb_test(NAME test_plural SOURCES test_plural.cpp LIBS pb_core)
