# The pure Maestro parts against bytes written out by hand, the settings' messages, and the
# driver on its serial link against a pseudo-terminal (a real tty: termios raw, EIO on hangup).
pb_test(NAME test_maestro_protocol SOURCES test_protocol.cpp LIBS pb_maestro_protocol)
pb_test(NAME test_maestro_usb_requests SOURCES test_usb_requests.cpp LIBS pb_maestro_protocol)
pb_test(NAME test_maestro_settings SOURCES test_maestro_settings.cpp LIBS pb_maestro_settings)
pb_test(NAME test_maestro_serial_driver SOURCES test_serial_driver.cpp LIBS pb_driver_maestro util)
pb_test(NAME test_maestro_usb_link SOURCES test_usb_link.cpp LIBS pb_driver_maestro)
