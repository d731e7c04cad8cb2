pb_test(NAME test_udev_rules SOURCES test_udev_rules.cpp LIBS pb_daemon)
