# Kernel-in-the-loop tests: Debian's own kernel boots under qemu (TCG) with the host's root
# read-only plus a tmpfs overlay, so test programs built here run inside it against real
# kernel interfaces (uhid, hidraw, dummy_hcd + USB gadgets). ctest label `kernel`.
#   kernel_vm_setup   the fixture: downloads and prepares the kernel (setup.sh; cached)
#   kernel.*          each boots one VM (runvm.sh) and runs one program in it
if(NOT PB_SYSTEM_TESTS)  # CMakeLists.txt: the sanitizer tree leaves them out
  return()
endif()
set(PB_KERNEL_VM_DIR ${CMAKE_BINARY_DIR}/kernel-vm CACHE PATH "Where setup.sh keeps the test kernel")
set(_vm ${CMAKE_CURRENT_SOURCE_DIR})
include_directories(${CMAKE_SOURCE_DIR}/tests)  # support/...

add_test(NAME kernel_vm_setup COMMAND sh ${_vm}/setup.sh ${PB_KERNEL_VM_DIR})
set_tests_properties(kernel_vm_setup PROPERTIES FIXTURES_SETUP kernel_vm LABELS kernel TIMEOUT 1200)

# pb_kernel_test(NAME n MODULES m... COMMAND program args...): boot a VM, load the modules,
# run the command; the test passes when the command exits 0 inside the VM.
# One VM at a time (the lock), but beside a test that needs little CPU: with PROCESSORS 2 the
# five-minute soak waited for the VMs and they for it (command 2's last step 573 s on 2 cores;
# 326 s with the lock).
function(pb_kernel_test)
  cmake_parse_arguments(K "" "NAME" "MODULES;COMMAND" ${ARGN})
  add_test(NAME kernel.${K_NAME}
    COMMAND sh ${_vm}/runvm.sh ${PB_KERNEL_VM_DIR} ${_vm}/guest/run-with-modules.sh ${K_MODULES} -- ${K_COMMAND})
  set_tests_properties(kernel.${K_NAME} PROPERTIES FIXTURES_REQUIRED kernel_vm LABELS kernel TIMEOUT 600
    RESOURCE_LOCK pb_kernel_vm)
endfunction()

add_executable(test_vm_hid_driver test_vm_hid_driver.cpp)
set_target_properties(test_vm_hid_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_vm_hid_driver PRIVATE pb_driver_hid GTest::gtest_main)
pb_kernel_test(NAME hid_uhid_driver MODULES uhid hid-generic COMMAND $<TARGET_FILE:test_vm_hid_driver>)

add_executable(test_vm_hid_gadget test_vm_hid_gadget.cpp)
set_target_properties(test_vm_hid_gadget PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_vm_hid_gadget PRIVATE pb_driver_hid GTest::gtest_main)
pb_kernel_test(NAME hid_usb_gadget MODULES dummy_hcd libcomposite usb_f_hid usbhid hid-generic
  COMMAND $<TARGET_FILE:test_vm_hid_gadget>)

add_executable(test_vm_can_driver test_vm_can_driver.cpp)
set_target_properties(test_vm_can_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_vm_can_driver PRIVATE pb_driver_can GTest::gtest_main)
pb_kernel_test(NAME can_vcan_driver MODULES can can_raw vcan COMMAND $<TARGET_FILE:test_vm_can_driver>)

# PCA9685 on i2c-stub (a register file at 0x40 on an SMBus-only adapter): the driver's init
# bytes, LED bytes and release read back; then the real daemon running a panel on it.
add_executable(test_vm_pca9685_driver test_vm_pca9685_driver.cpp)
set_target_properties(test_vm_pca9685_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_vm_pca9685_driver PRIVATE pb_driver_pca9685 GTest::gtest_main)
pb_kernel_test(NAME pca9685_stub_driver MODULES i2c-dev i2c-stub chip_addr=0x40
  COMMAND $<TARGET_FILE:test_vm_pca9685_driver>)

# `panelbridge run` in the VM, in one boot: the PCA9685 gauges panel (test_vm_pca9685_panel.cpp),
# and one panel on every kernel family through the boundaries of issue 13 (start, unplug and
# back, CAN link down and up, reload, stop; test_vm_panel_boundaries.cpp: uhid, vcan, i2c-stub,
# a CDC-ACM Maestro, gpio-sim lamps and stepper lines), each checked by recording_check.
add_executable(test_vm_panel_run test_vm_pca9685_panel.cpp test_vm_panel_boundaries.cpp)
set_target_properties(test_vm_panel_run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_vm_panel_run PRIVATE pb_config pb_pca9685_pure pb_recording_check GTest::gtest)
target_compile_definitions(test_vm_panel_run PRIVATE PB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_vm_panel_run panelbridge)
pb_kernel_test(NAME panel_run MODULES i2c-dev i2c-stub chip_addr=0x40 uhid hid-generic can can_raw vcan gpio-sim
  dummy_hcd libcomposite usb_f_acm cdc_acm
  COMMAND $<TARGET_FILE:test_vm_panel_run> $<TARGET_FILE:panelbridge>)

# Maestro: the serial command port over a real CDC-ACM gadget (/dev/ttyACM0 <-> /dev/ttyGS0),
# and native USB (libusb) against a FunctionFS gadget that answers as a Micro Maestro 6.
add_executable(test_vm_maestro_acm test_vm_maestro_acm.cpp)
set_target_properties(test_vm_maestro_acm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_vm_maestro_acm PRIVATE pb_driver_maestro GTest::gtest_main)
pb_kernel_test(NAME maestro_acm_serial MODULES dummy_hcd libcomposite usb_f_acm cdc_acm
  COMMAND $<TARGET_FILE:test_vm_maestro_acm>)
add_executable(test_vm_maestro_ffs test_vm_maestro_ffs.cpp)
set_target_properties(test_vm_maestro_ffs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_vm_maestro_ffs PRIVATE pb_driver_maestro GTest::gtest_main)
pb_kernel_test(NAME maestro_ffs_usb MODULES dummy_hcd libcomposite usb_f_fs
  COMMAND $<TARGET_FILE:test_vm_maestro_ffs> --gtest_filter=*ControlRequestsAndDecodedVariables)
pb_kernel_test(NAME maestro_ffs_usb_mini MODULES dummy_hcd libcomposite usb_f_fs
  COMMAND $<TARGET_FILE:test_vm_maestro_ffs> --gtest_filter=*MiniMaestro12*)

# gpio: a gpio-sim chip made over configfs; pulls set and values read through its sysfs files;
# encoder edges counted by the core's EncoderInput.
add_executable(test_vm_gpio_driver test_vm_gpio_driver.cpp)
set_target_properties(test_vm_gpio_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_vm_gpio_driver PRIVATE pb_driver_gpio pb_core GTest::gtest_main)
pb_kernel_test(NAME gpio_sim_driver MODULES gpio-sim COMMAND $<TARGET_FILE:test_vm_gpio_driver>)

# stepper: step/dir/enable lines on a gpio-sim chip; dir and enable levels read back from the
# sim's value files, steps from the driver's counters (gpio-sim outputs cannot be watched).
add_executable(test_vm_stepper_driver test_vm_stepper_driver.cpp)
set_target_properties(test_vm_stepper_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_vm_stepper_driver PRIVATE pb_driver_stepper GTest::gtest_main)
pb_kernel_test(NAME stepper_gpio_sim MODULES gpio-sim COMMAND $<TARGET_FILE:test_vm_stepper_driver>)

# `panelbridge devices` against real kernel devices: a gpio-sim chip, the i2c-stub bus, vcan.
pb_kernel_test(NAME devices_listing MODULES gpio-sim i2c-dev i2c-stub chip_addr=0x40 can vcan
  COMMAND /bin/sh ${_vm}/guest/devices-listing.sh $<TARGET_FILE:panelbridge>)

# A whole panel on a gpio-sim chip: switch and encoder pulls become datarefs, lamps driven from
# a block's visibility and from a dataref threshold read back from the sim.
add_executable(test_vm_gpio_panel test_vm_gpio_panel.cpp)
set_target_properties(test_vm_gpio_panel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(test_vm_gpio_panel PRIVATE pb_daemon GTest::gtest_main)
pb_kernel_test(NAME gpio_sim_panel MODULES gpio-sim COMMAND $<TARGET_FILE:test_vm_gpio_panel>)
