# stepper: gauge steppers on step/dir drivers. The motion planner is pure and lives in core
# (core/io/stepper_motion); the settings only read YAML; the driver owns a worker thread per
# device and drives GPIO lines through the gpio family's line wrapper (pb_gpio_lines).
add_library(pb_stepper_settings STATIC stepper_settings.cpp)
target_include_directories(pb_stepper_settings PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pb_stepper_settings PUBLIC pb_core pb_config)

find_package(Threads REQUIRED)
pb_driver_family(NAME stepper
  SOURCES gpio_step_dir_pins.cpp stepper_driver.cpp
  LIBS pb_stepper_settings pb_gpio_lines Threads::Threads)
