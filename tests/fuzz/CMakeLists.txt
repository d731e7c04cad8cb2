# libFuzzer targets: built only with -DPB_FUZZ=ON and clang (scripts/run-fuzzers.sh does that in
# build-fuzz). Each target is pb_fuzz_<name>; scripts/run-fuzzers.sh runs every one it finds.
if(NOT PB_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PB_FUZZ=ON needs clang++ (libFuzzer); configure with CXX=clang++-14")
endif()

# pb_fuzz_target(NAME obj8_parser SOURCES f.cpp LIBS pb_core): one line per target.
function(pb_fuzz_target)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(pb_fuzz_${F_NAME} ${F_SOURCES})
  target_compile_options(pb_fuzz_${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(pb_fuzz_${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(pb_fuzz_${F_NAME} PRIVATE ${F_LIBS})
  set_target_properties(pb_fuzz_${F_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  set_property(GLOBAL APPEND PROPERTY PB_FUZZ_TARGETS pb_fuzz_${F_NAME})
endfunction()

pb_fuzz_target(NAME obj8_parser SOURCES fuzz_obj8_parser.cpp LIBS pb_core)
pb_fuzz_target(NAME hid_descriptor SOURCES fuzz_hid_descriptor.cpp LIBS pb_hid_descriptor)
pb_fuzz_target(NAME maestro_answers SOURCES fuzz_maestro_answers.cpp LIBS pb_maestro_protocol)
pb_fuzz_target(NAME mobiflight_lines SOURCES fuzz_mobiflight_lines.cpp LIBS pb_mobiflight_protocol)
# Issue 17: CAN frames (signals, CANaerospace), Modbus replies (planner, split, codec), the whole panel loader, X-Plane datagrams (the wire code compiled in alone: the
# link's Asio parts are not needed to validate a packet), DataRefs.txt.
# The loader's sources without yaml_edit.cpp (the console's editor, not the loader: its
# recursive FlowValue does not compile with clang 14 against g++ 12's <vector>).
file(GLOB _pb_fuzz_config_sources ${CMAKE_SOURCE_DIR}/config/*.cpp)
list(FILTER _pb_fuzz_config_sources EXCLUDE REGEX "yaml_edit\\.cpp$")
pb_fuzz_target(NAME panel_loader SOURCES fuzz_panel_loader.cpp ${_pb_fuzz_config_sources} LIBS pb_core yaml-cpp)
target_include_directories(pb_fuzz_panel_loader PRIVATE ${CMAKE_SOURCE_DIR})
pb_fuzz_target(NAME xplane_packets SOURCES fuzz_xplane_packets.cpp ${CMAKE_SOURCE_DIR}/links/xplane/udp/xplane_wire.cpp
               LIBS pb_core)
target_include_directories(pb_fuzz_xplane_packets PRIVATE ${CMAKE_SOURCE_DIR})
pb_fuzz_target(NAME datarefs_txt SOURCES fuzz_datarefs_txt.cpp LIBS pb_core)
pb_fuzz_target(NAME can_frames SOURCES fuzz_can_frames.cpp LIBS pb_can_codec)
# The planner and the codec compiled in alone (pb_driver_modbus brings libmodbus and Asio).
pb_fuzz_target(NAME modbus_replies SOURCES fuzz_modbus_replies.cpp ${CMAKE_SOURCE_DIR}/drivers/modbus/read_planner.cpp
               ${CMAKE_SOURCE_DIR}/drivers/modbus/value_codec.cpp ${CMAKE_SOURCE_DIR}/drivers/modbus/settings.cpp LIBS pb_core)
target_include_directories(pb_fuzz_modbus_replies PRIVATE ${CMAKE_SOURCE_DIR})

# The web console: HTTP requests through the access rules and routes, WebSocket messages
# through the console's reader (compiled in alone: pb_daemon brings every driver).
pb_fuzz_target(NAME web_console SOURCES fuzz_web_console.cpp ${CMAKE_SOURCE_DIR}/daemon/console/web/console_message.cpp LIBS pb_web)
target_include_directories(pb_fuzz_web_console PRIVATE ${CMAKE_SOURCE_DIR})

pb_fuzz_target(NAME mqtt_payload SOURCES fuzz_mqtt_payload.cpp LIBS pb_mqtt_wire)
# X-Plane's Web API answers (REST bodies, WebSocket messages, base64) through the link's parsers.
pb_fuzz_target(NAME webapi_messages SOURCES fuzz_webapi_messages.cpp LIBS pb_xplane_web_messages)

# `cmake --build build-fuzz --target pb_fuzzers` builds every target above (and only those).
get_property(_pb_fuzz_targets GLOBAL PROPERTY PB_FUZZ_TARGETS)
add_custom_target(pb_fuzzers DEPENDS ${_pb_fuzz_targets})
