# Debian 12 packages only. Asio is compiled once, in pb_asio (BOOST_ASIO_SEPARATE_COMPILATION),
# so that no other translation unit pays for its implementation.
find_package(Boost 1.81 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(LIBSYSTEMD IMPORTED_TARGET libsystemd)
pkg_check_modules(LIBUDEV IMPORTED_TARGET libudev)
pkg_check_modules(HIDAPI IMPORTED_TARGET hidapi-hidraw)
pkg_check_modules(LIBMODBUS IMPORTED_TARGET libmodbus)
pkg_check_modules(LIBGPIOD IMPORTED_TARGET libgpiodcxx)
pkg_check_modules(LIBUSB IMPORTED_TARGET libusb-1.0)
pkg_check_modules(LIBMOSQUITTO IMPORTED_TARGET libmosquitto)
find_package(nlohmann_json 3 REQUIRED)

add_library(pb_asio STATIC ${CMAKE_SOURCE_DIR}/drivers/common/asio_impl.cpp)
target_compile_definitions(pb_asio PUBLIC BOOST_ASIO_SEPARATE_COMPILATION BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(pb_asio PUBLIC Boost::headers Threads::Threads)
