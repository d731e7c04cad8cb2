# config: YAML panel file -> typed, validated configuration. Depends on core only.
file(GLOB PB_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pb_config STATIC ${PB_CONFIG_SOURCES})
target_include_directories(pb_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pb_config PUBLIC pb_core yaml-cpp)
