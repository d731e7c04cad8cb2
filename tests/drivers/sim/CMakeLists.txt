pb_test(NAME test_sim_generator SOURCES test_sim_generator.cpp LIBS pb_driver_sim)
pb_test(NAME test_sim_driver SOURCES test_sim_driver.cpp LIBS pb_driver_sim)
pb_test(NAME test_output_recorder SOURCES test_output_recorder.cpp LIBS pb_driver_sim)
