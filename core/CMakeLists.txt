# core: pure C++ (no OS, no Boost, no I/O). Every .cpp below core/ belongs to pb_core.
file(GLOB_RECURSE PB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pb_core STATIC ${PB_CORE_SOURCES})
target_include_directories(pb_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
