# tests/firmware (ctest label `firmware`): the real MobiFlight firmware, release 3.1.1, built
# from ../shared/firmware/mobiflight in place (build_firmware.sh: Debian's gcc-avr, avr-libc and
# arduino-core-avr, no PlatformIO) and run in simavr by mf_board_sim (libsimavr), its USART0
# on a pty; the tests run the real `panelbridge run` against it and a fake X-Plane.
# Where a package is missing the tests still build and skip, naming it.
set(_fw_src "${PB_SHARED_DIR}/firmware/mobiflight")
set(_fw_missing "")
find_program(PB_AVR_GCC avr-gcc)
find_program(PB_AVR_GXX avr-g++)
if(NOT PB_AVR_GCC OR NOT PB_AVR_GXX)
  list(APPEND _fw_missing gcc-avr)
endif()
if(NOT EXISTS /usr/lib/avr/include/avr/io.h)
  list(APPEND _fw_missing avr-libc)
endif()
if(NOT EXISTS /usr/share/arduino/hardware/arduino/avr/cores/arduino/Arduino.h)
  list(APPEND _fw_missing arduino-core-avr)
endif()
pkg_check_modules(SIMAVR QUIET simavr)
if(NOT SIMAVR_FOUND)
  list(APPEND _fw_missing "libsimavr-dev (and simavr)")
endif()
find_library(PB_LIBELF elf)
find_path(PB_GELF_H gelf.h)
if(NOT PB_LIBELF OR NOT PB_GELF_H)
  list(APPEND _fw_missing libelf-dev)
endif()
if(NOT EXISTS "${_fw_src}/firmware/src/mobiflight.cpp")
  list(APPEND _fw_missing "the firmware source at ${_fw_src}")
endif()
list(JOIN _fw_missing ", " _fw_missing_text)

# Where the ELF is built; two build trees (the normal and the ASan one) may share one folder,
# so CI builds the firmware once (build_firmware.sh rebuilds only what changed).
set(PB_FIRMWARE_DIR "${CMAKE_BINARY_DIR}/firmware" CACHE PATH "Where tests/firmware builds the MobiFlight firmware")
set(_fw_dir "${PB_FIRMWARE_DIR}")
set(_fw_elf "${_fw_dir}/mobiflight_mega.elf")
if(_fw_missing_text STREQUAL "")
  file(GLOB_RECURSE _fw_sources CONFIGURE_DEPENDS "${_fw_src}/*.cpp" "${_fw_src}/*.c" "${_fw_src}/*.h")
  add_custom_command(OUTPUT ${_fw_elf}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/build_firmware.sh ${_fw_src} ${_fw_dir}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/build_firmware.sh ${_fw_sources}
    COMMENT "Building the MobiFlight firmware 3.1.1 for an ATmega2560 (avr-gcc)"
    VERBATIM)
  add_custom_target(mobiflight_firmware ALL DEPENDS ${_fw_elf})

  add_executable(mf_board_sim mf_board_sim.cpp)
  target_include_directories(mf_board_sim SYSTEM PRIVATE ${SIMAVR_INCLUDE_DIRS})
  target_link_libraries(mf_board_sim PRIVATE ${SIMAVR_LINK_LIBRARIES} ${PB_LIBELF} util)
  # The simulator runs the AVR instruction by instruction: sanitizers would only slow it down.
  target_compile_options(mf_board_sim PRIVATE -fno-sanitize=all)
  target_link_options(mf_board_sim PRIVATE -fno-sanitize=all)
  set_target_properties(mf_board_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

pb_test(NAME test_firmware_mobiflight SOURCES test_firmware_mobiflight.cpp
        LIBS pb_fake_xplane nlohmann_json::nlohmann_json LABELS firmware TIMEOUT 600)
target_compile_definitions(test_firmware_mobiflight PRIVATE
  PB_FIRMWARE_ELF="${_fw_elf}"
  PB_BOARD_SIM="${CMAKE_BINARY_DIR}/bin/mf_board_sim"
  PB_FIRMWARE_MISSING="${_fw_missing_text}")
add_dependencies(test_firmware_mobiflight panelbridge)
if(_fw_missing_text STREQUAL "")
  add_dependencies(test_firmware_mobiflight mf_board_sim mobiflight_firmware)
endif()
