# What every family shares (drivers/): the fault limiter.
pb_test(NAME test_fault_limiter SOURCES test_fault_limiter.cpp LIBS pb_drivers)
