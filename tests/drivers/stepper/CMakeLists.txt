# The stepper family: YAML settings, and the driver with fake pins (real time, real thread).
pb_test(NAME test_stepper_settings SOURCES test_stepper_settings.cpp LIBS pb_stepper_settings)
pb_test(NAME test_stepper_driver SOURCES test_stepper_driver.cpp LIBS pb_driver_stepper)
