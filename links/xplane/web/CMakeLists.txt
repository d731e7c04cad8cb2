# X-Plane's local Web API, the link's second transport: what UDP cannot do (held commands, data
# datarefs as text). web_messages is pure (the fuzzer links it alone); web_api_link moves them
# over Boost.Beast on the loop.
add_library(pb_xplane_web_messages STATIC web_messages.cpp web_api_config.cpp)
target_include_directories(pb_xplane_web_messages PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/core)
target_link_libraries(pb_xplane_web_messages PUBLIC nlohmann_json::nlohmann_json)

add_library(pb_xplane_web STATIC web_api_link.cpp)
target_link_libraries(pb_xplane_web PUBLIC pb_xplane_web_messages pb_config pb_beast pb_core)
