# Install layout beyond the binary (daemon/) and the systemd files (systemd/), and the Debian
# package: `cpack -G DEB` in the build dir gives panelbridge_<version>_<arch>.deb.

# Example panels: whatever config/examples holds when installing (install(DIRECTORY) reads the
# folder then, not at configure time).
install(DIRECTORY ${CMAKE_SOURCE_DIR}/config/examples/ DESTINATION share/panelbridge/examples)
# The JSON Schema of the panel file, for editors (yaml-language-server).
install(FILES ${CMAKE_SOURCE_DIR}/config/panel.schema.json DESTINATION share/panelbridge)

# Docs found at install time (README, LICENSE, docs/*.md); none of them is required.
install(CODE "set(_pb_src \"${CMAKE_SOURCE_DIR}\")")
install(CODE [[
  file(GLOB _pb_docs "${_pb_src}/README*" "${_pb_src}/LICENSE*" "${_pb_src}/COPYING*"
       "${_pb_src}/docs/*.md")
  if(_pb_docs)
    file(INSTALL DESTINATION "${CMAKE_INSTALL_PREFIX}/share/doc/panelbridge" TYPE FILE
         FILES ${_pb_docs})
  endif()
]])

# /etc/panelbridge/example.yaml, a conffile (dpkg keeps local edits on upgrade): the first
# config/examples/*.yaml, or PB_ETC_EXAMPLE to choose another, or a comment-only stub while the
# examples folder is empty. Always /etc, whatever the prefix: that is where the unit reads
# /etc/panelbridge/%i.yaml.
set(PB_ETC_EXAMPLE "demo.yaml" CACHE STRING "Example in config/examples/ installed as /etc/panelbridge/example.yaml")
install(CODE "set(_pb_etc_example \"${PB_ETC_EXAMPLE}\")
set(_pb_etc_stub \"${CMAKE_SOURCE_DIR}/systemd/example.yaml\")
set(_pb_etc_out \"${CMAKE_BINARY_DIR}/packaging/example.yaml\")")
install(CODE [[
  if(_pb_etc_example)
    set(_pb_pick "${_pb_src}/config/examples/${_pb_etc_example}")
  else()
    file(GLOB _pb_examples "${_pb_src}/config/examples/*.yaml")
    list(SORT _pb_examples)
    list(LENGTH _pb_examples _pb_n)
    if(_pb_n GREATER 0)
      list(GET _pb_examples 0 _pb_pick)
    else()
      set(_pb_pick "${_pb_etc_stub}")
    endif()
  endif()
  configure_file("${_pb_pick}" "${_pb_etc_out}" COPYONLY)
  file(INSTALL DESTINATION "/etc/panelbridge" TYPE FILE
       PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ FILES "${_pb_etc_out}")
]])

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME panelbridge)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Bridge between home-cockpit panels and X-Plane")
# One string (several arguments would join with ';'); CPack indents the lines for control.
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "panelbridge reads switches, encoders and axes from USB HID, CAN, Modbus, GPIO and I2C\n"
    "devices, drives gauges, servos and lamps from X-Plane datarefs, and animates them from the\n"
    "aircraft's OBJ8 files. One systemd instance per panel: panelbridge@NAME.service.")
set(PB_PACKAGE_MAINTAINER "panelbridge developers <panelbridge@localhost>"
    CACHE STRING "Maintainer field of the .deb")
set(CPACK_PACKAGE_CONTACT "${PB_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Library dependencies come from dpkg-shlibdeps (dpkg-dev; CPack finds ELF files with `file`).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# systemd: the package is a systemd service (sysusers in postinst, Type=notify);
# procps: /bin/kill in ExecReload.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd, procps")
# udev applies the device rules; a container without it still runs the sim driver.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "udev")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_SOURCE_DIR}/systemd/debian/postinst
    ${CMAKE_SOURCE_DIR}/systemd/debian/prerm
    ${CMAKE_SOURCE_DIR}/systemd/debian/postrm
    ${CMAKE_SOURCE_DIR}/systemd/debian/conffiles)
# Maintainer scripts 0755 and conffiles 0644 inside control.tar, whatever the checkout's modes.
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
