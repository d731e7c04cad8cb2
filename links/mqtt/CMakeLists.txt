# The share link: datarefs shared between the cockpit's panels through an MQTT broker.
# pb_mqtt_wire is the pure part (topics, payloads, the gives list, name patterns): no I/O, no
# libmosquitto, so the fuzzer links it alone. pb_mqtt adds the config reader and the link, the
# only files that touch libmosquitto and sockets.
add_library(pb_mqtt_wire STATIC
  share_pattern.cpp
  topics.cpp
  payload.cpp
  gives_payload.cpp)
target_include_directories(pb_mqtt_wire PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pb_mqtt_wire PUBLIC nlohmann_json::nlohmann_json)

add_library(pb_mqtt STATIC
  share_config.cpp
  give_pacer.cpp
  panel_directory.cpp
  connect_failure.cpp
  mqtt_link.cpp
  link_connection.cpp
  link_outgoing.cpp
  link_incoming.cpp
  broker_probe.cpp)
target_link_libraries(pb_mqtt PUBLIC pb_mqtt_wire pb_config pb_asio PRIVATE PkgConfig::LIBMOSQUITTO)
