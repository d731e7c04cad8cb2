# The fake X-Plane Web API (REST + WebSocket, ../shared/xplane-webapi) is a library: the Web API
# client's tests drive it over real sockets on 127.0.0.1. Its own tests use a small Beast client.
# Beast comes compiled once from pb_beast (links/common), Asio from pb_asio.
add_library(pb_fake_web_api STATIC fake_web_api.cpp)
target_include_directories(pb_fake_web_api PUBLIC ${CMAKE_SOURCE_DIR}/tests/links/xplane/web)
target_link_libraries(pb_fake_web_api PUBLIC pb_beast nlohmann_json::nlohmann_json)

pb_test(NAME test_fake_web_api SOURCES test_fake_web_api.cpp LIBS pb_fake_web_api LABELS socket)
# The link against the stand-in.
pb_test(NAME test_web_api_link SOURCES test_web_api_link.cpp LIBS pb_fake_web_api pb_xplane_web LABELS socket TIMEOUT 180)
