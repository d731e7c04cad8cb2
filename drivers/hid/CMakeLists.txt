# hid: USB HID devices through hidraw. The descriptor parser, decoder and encoder are pure
# (pb_hid_descriptor: no hidapi, no I/O) so their tests and the fuzzer link only them; the
# driver family adds hidapi enumeration, the hidraw node in the Asio loop and udev hot-plug.
pb_driver_pure(pb_hid_descriptor
  SOURCES report_descriptor.cpp channel_table.cpp channel_listing.cpp report_decoder.cpp report_encoder.cpp)

pb_driver_family(NAME hid
  SOURCES hid_settings.cpp hidraw_node.cpp hid_enumeration.cpp udev_monitor.cpp hid_driver.cpp
  LIBS pb_hid_descriptor PkgConfig::HIDAPI PkgConfig::LIBUDEV)
