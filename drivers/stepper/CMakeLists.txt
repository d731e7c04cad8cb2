# stepper: gauge steppers on step/dir drivers. The motion planner is pure and lives in core
# (core/io/stepper_motion); the settings only read YAML; the driver owns a worker thread per
# device and drives GPIO lines through the gpio family's line wrapper (pb_gpio_lines).
pb_driver_settings(pb_stepper_settings SOURCES stepper_settings.cpp)

find_package(Threads REQUIRED)
pb_driver_family(NAME stepper
  SOURCES gpio_step_dir_pins.cpp stepper_driver.cpp
  LIBS pb_stepper_settings pb_gpio_lines Threads::Threads)
