# The pure CAN parts (codec, frame layouts, CANaerospace), against frames written out by hand.
pb_test(NAME test_can_signal_codec SOURCES test_signal_codec.cpp LIBS pb_can_codec)
pb_test(NAME test_can_frame_codec SOURCES test_frame_codec.cpp LIBS pb_can_codec)
pb_test(NAME test_can_canaerospace SOURCES test_canaerospace.cpp LIBS pb_can_codec)
pb_test(NAME test_can_settings SOURCES test_can_settings.cpp LIBS pb_can_settings)
pb_test(NAME test_can_driver SOURCES test_can_driver.cpp LIBS pb_driver_can)

# build/bin/bench_can [frames]: frames/s read, decoded and delivered over a socketpair (no pass/fail).
pb_bench(NAME bench_can SOURCES bench_can.cpp LIBS pb_driver_can GTest::gtest)
