# One test executable per unit of core/io: every test_<unit>.cpp here.
file(GLOB _units CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${_units})
  get_filename_component(name ${src} NAME_WE)
  pb_test(NAME ${name} SOURCES ${src} LIBS pb_core)
endforeach()
