# The X-Plane UDP link. Pure parts (wire format, subscription table, pacing, DREF limit,
# liveness, beacon tracking) have no I/O; xplane_link.cpp is the only file that touches sockets.
add_library(pb_xplane_udp STATIC
  xplane_wire.cpp
  xplane_config.cpp
  subscription_table.cpp
  request_pacer.cpp
  dref_limiter.cpp
  liveness.cpp
  text_elements.cpp
  beacon_tracker.cpp
  beacon_socket.cpp
  xplane_link.cpp)
target_include_directories(pb_xplane_udp PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pb_xplane_udp PUBLIC pb_config pb_asio pb_xplane_web_messages)
