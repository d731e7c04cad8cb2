# The share link. Pure parts (patterns, topics, payloads, the gives list, coalescing, the panel
# directory, failure sentences) are unit tests; the link itself runs against a real mosquitto
# started per test (mosquitto_broker.hpp; skipped loudly without /usr/sbin/mosquitto).
pb_test(NAME test_mqtt_share_pattern SOURCES test_share_pattern.cpp LIBS pb_mqtt_wire)
pb_test(NAME test_mqtt_topics SOURCES test_topics.cpp LIBS pb_mqtt_wire)
pb_test(NAME test_mqtt_payload SOURCES test_payload.cpp LIBS pb_mqtt_wire)
pb_test(NAME test_mqtt_share_config SOURCES test_share_config.cpp LIBS pb_mqtt)
pb_test(NAME test_mqtt_give_pacer SOURCES test_give_pacer.cpp LIBS pb_mqtt)
pb_test(NAME test_mqtt_panel_directory SOURCES test_panel_directory.cpp LIBS pb_mqtt)
pb_test(NAME test_mqtt_connect_failure SOURCES test_connect_failure.cpp LIBS pb_mqtt PkgConfig::LIBMOSQUITTO)

# Another panel as a process of its own, for SIGKILL (its Last Will); built with the tests that run it.
add_executable(mqtt_share_peer EXCLUDE_FROM_ALL share_peer.cpp)
target_link_libraries(mqtt_share_peer PRIVATE pb_mqtt)
set_target_properties(mqtt_share_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

set(_pb_mqtt_socket_tests test_mqtt_link test_mqtt_link_recovery test_mqtt_link_bad_payloads test_mqtt_link_load)
foreach(t IN LISTS _pb_mqtt_socket_tests)
  pb_test(NAME ${t} SOURCES ${t}.cpp LIBS pb_mqtt PkgConfig::LIBMOSQUITTO LABELS socket TIMEOUT 180)
  add_dependencies(${t} mqtt_share_peer)
  target_compile_definitions(${t} PRIVATE PB_SHARE_PEER="$<TARGET_FILE:mqtt_share_peer>")
endforeach()
