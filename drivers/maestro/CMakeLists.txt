# maestro: Pololu Maestro servo controllers. The serial command bytes and the USB request table
# are pure (pb_maestro_protocol: no I/O, no Asio, no YAML) so their tests link only them.
pb_driver_pure(pb_maestro_protocol SOURCES protocol.cpp usb_requests.cpp)
pb_driver_settings(pb_maestro_settings SOURCES maestro_settings.cpp LIBS pb_maestro_protocol)

# The driver family: the serial port in the Asio loop, or libusb control transfers.
pb_driver_family(NAME maestro
  SOURCES serial_link.cpp usb_link.cpp maestro_driver.cpp
  LIBS pb_maestro_settings PkgConfig::LIBUSB)
