# The pure gpio parts (debouncer, matrix scan, line texts, event clock) and the settings and
# channel binding, none of which needs a GPIO chip; tests/kernel/ has the gpio-sim test.
pb_test(NAME test_gpio_debouncer SOURCES test_debouncer.cpp LIBS pb_gpio_logic)
pb_test(NAME test_gpio_matrix_scan SOURCES test_matrix_scan.cpp LIBS pb_gpio_logic)
pb_test(NAME test_gpio_line_spec SOURCES test_line_spec.cpp LIBS pb_gpio_logic)
pb_test(NAME test_gpio_event_clock SOURCES test_event_clock.cpp LIBS pb_gpio_logic)
pb_test(NAME test_gpio_settings SOURCES test_gpio_settings.cpp LIBS pb_gpio_settings)
pb_test(NAME test_gpio_channels SOURCES test_gpio_channels.cpp LIBS pb_driver_gpio)
