# systemd: unit, sysusers and udev files (installed; no code).
# Destinations are relative to the install prefix: /usr in the .deb (cmake/Packaging.cmake), so
# /usr/lib/systemd/system, /usr/lib/sysusers.d and /usr/lib/udev/rules.d; a plain
# `cmake --install` into /usr/local lands in /usr/local/lib/..., which systemd, sysusers and
# udev search too.

# The unit names the binary by absolute path. The source file says /usr/bin/panelbridge, so it
# checks as it stands (systemd-analyze security); installing rewrites the path for the prefix
# actually used, read at install time because cpack installs with its own prefix (/usr).
install(CODE "set(_pb_unit_src \"${CMAKE_CURRENT_SOURCE_DIR}/panelbridge@.service\")
set(_pb_unit_out \"${CMAKE_CURRENT_BINARY_DIR}/install/panelbridge@.service\")")
install(CODE [[
  file(READ "${_pb_unit_src}" _pb_unit)
  string(REPLACE "ExecStart=/usr/bin/panelbridge " "ExecStart=${CMAKE_INSTALL_PREFIX}/bin/panelbridge "
         _pb_unit "${_pb_unit}")
  file(WRITE "${_pb_unit_out}" "${_pb_unit}")
  file(INSTALL DESTINATION "${CMAKE_INSTALL_PREFIX}/lib/systemd/system" TYPE FILE
       PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ FILES "${_pb_unit_out}")
]])
install(FILES panelbridge.sysusers DESTINATION lib/sysusers.d RENAME panelbridge.conf)
install(FILES 60-panelbridge.rules DESTINATION lib/udev/rules.d)
install(FILES README.md DESTINATION share/doc/panelbridge RENAME systemd.md)
# Drop-ins for one instance: its web console saves its panel file (web-save.conf), it has a CAN
# bus (can.conf), it finds USB HID devices the moment they are plugged in (hid-hotplug.conf).
install(FILES web-save.conf can.conf hid-hotplug.conf DESTINATION share/panelbridge/systemd)
