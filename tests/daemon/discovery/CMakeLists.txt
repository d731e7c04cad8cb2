pb_test(NAME test_device_discovery SOURCES test_device_discovery.cpp LIBS pb_daemon)
