pb_driver_family(NAME sim
  SOURCES sim_settings.cpp sim_generator.cpp sim_driver.cpp output_recorder.cpp
  LIBS nlohmann_json::nlohmann_json)
