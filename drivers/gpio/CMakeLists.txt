# gpio: GPIO lines through libgpiod 1.6 (v1 API). Pure parts first (pb_gpio_logic: debouncer,
# matrix scan, line specs, event clock; no libgpiod, no Asio) so their tests run anywhere.
pb_driver_pure(pb_gpio_logic SOURCES debouncer.cpp matrix_scan.cpp line_spec.cpp event_clock.cpp)

# The reusable chip/output-line wrapper (gpio_chip.hpp); the stepper family links it too.
add_library(pb_gpio_lines STATIC gpio_chip.cpp)
target_include_directories(pb_gpio_lines PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pb_gpio_lines PUBLIC PkgConfig::LIBGPIOD)

pb_driver_settings(pb_gpio_settings SOURCES gpio_settings.cpp LIBS pb_gpio_logic)

# The driver family: event fds and the matrix timer in the Asio loop.
pb_driver_family(NAME gpio
  SOURCES gpio_driver.cpp gpio_channels.cpp
  LIBS pb_gpio_settings pb_gpio_lines)
