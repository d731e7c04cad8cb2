# What every family shares (drivers/): the fault limiter, the serial port.
pb_test(NAME test_fault_limiter SOURCES test_fault_limiter.cpp LIBS pb_drivers)
# The serial port the Maestro and MobiFlight drivers share, against a pseudo-terminal.
pb_test(NAME test_tty_stream SOURCES test_tty_stream.cpp LIBS pb_drivers util)
pb_test(NAME test_device_lifecycle SOURCES test_device_lifecycle.cpp LIBS pb_drivers)
pb_test(NAME test_reconnect_setting SOURCES test_reconnect_setting.cpp LIBS pb_families)
