# The Modbus family: pure logic (settings, codec, planner, write queue, unit health) plus a
# thin libmodbus link and one worker thread per bus.
pb_driver_family(NAME modbus
  SOURCES
    settings.cpp settings_parse.cpp value_codec.cpp read_planner.cpp write_queue.cpp
    write_batcher.cpp unit_health.cpp modbus_link.cpp bus_worker.cpp modbus_driver.cpp
  LIBS PkgConfig::LIBMODBUS)
