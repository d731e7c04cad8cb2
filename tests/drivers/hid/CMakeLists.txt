# The pure HID parts, against real devices' descriptors (real_descriptors.hpp names each source).
pb_test(NAME test_hid_report_descriptor SOURCES test_report_descriptor.cpp LIBS pb_hid_descriptor)
pb_test(NAME test_hid_channel_table SOURCES test_channel_table.cpp LIBS pb_hid_descriptor)
pb_test(NAME test_hid_report_decoder SOURCES test_report_decoder.cpp LIBS pb_hid_descriptor)
pb_test(NAME test_hid_report_encoder SOURCES test_report_encoder.cpp LIBS pb_hid_descriptor)
pb_test(NAME test_hid_settings SOURCES test_hid_settings.cpp LIBS pb_driver_hid)

# build/bin/bench_hid: reports/s decoded and delivered for a 64-channel device (table, no pass/fail).
pb_bench(NAME bench_hid SOURCES bench_hid.cpp LIBS pb_hid_descriptor)
pb_test(NAME test_hid_driver SOURCES test_hid_driver.cpp LIBS pb_driver_hid)
# `devices --channels`: real descriptors listed folded, padding left out.
pb_test(NAME test_hid_channel_listing SOURCES test_channel_listing.cpp LIBS pb_hid_descriptor)
