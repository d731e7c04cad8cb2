# Modbus driver tests: pure units with plain values, then the driver against real peers (a
# libmodbus server over TCP on 127.0.0.1, and over RTU through a socat pty pair).
add_library(pb_modbus_test_support STATIC support/test_server.cpp support/socat_pair.cpp)
target_include_directories(pb_modbus_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pb_modbus_test_support PUBLIC pb_driver_modbus PkgConfig::LIBMODBUS)

foreach(unit value_codec read_planner write_queue write_batcher unit_health settings_parse)
  pb_test(NAME test_modbus_${unit} SOURCES test_${unit}.cpp LIBS pb_driver_modbus)
endforeach()
pb_test(NAME test_modbus_driver_tcp SOURCES test_driver_tcp.cpp LIBS pb_modbus_test_support LABELS integration)
pb_test(NAME test_modbus_driver_rtu SOURCES test_driver_rtu.cpp LIBS pb_modbus_test_support LABELS integration)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_modbus.cpp)
  pb_bench(NAME bench_modbus SOURCES bench_modbus.cpp LIBS pb_modbus_test_support)
endif()
