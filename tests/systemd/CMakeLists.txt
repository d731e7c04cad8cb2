# The systemd side, checked with the real tools (systemd-analyze, systemd-sysusers, cpack,
# dpkg-deb). Shell scripts, one per rule; exit 77 = the tool is missing here (ctest: skipped;
# in CI, PB_CI=1, a failure: tests/support/skip_or_fail.sh).
set(_pb_sd ${CMAKE_SOURCE_DIR}/systemd)
set(_pb_here ${CMAKE_CURRENT_SOURCE_DIR})

function(pb_systemd_test name script)
  add_test(NAME ${name} COMMAND sh ${CMAKE_SOURCE_DIR}/tests/support/skip_or_fail.sh sh ${_pb_here}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "systemd" SKIP_RETURN_CODE 77 TIMEOUT 120)
endfunction()

# Exposure of the unit as written must stay in systemd-analyze's "OK" band (<= 2.0).
pb_systemd_test(systemd_unit_security unit_security.sh ${_pb_sd}/panelbridge@.service 2.0)
# Least privilege (issue 17): the unit as shipped (the web console's state directory included)
# at 1.5 or below, and with the drop-in that lets one instance save its panel file
# (web-save.conf) or find HID devices the moment they are plugged (hid-hotplug.conf). A CAN
# panel's drop-in (can.conf: AF_CAN, an "exotic" family to systemd-analyze) costs 0.3 for
# that instance only: 1.6 or below.
pb_systemd_test(systemd_unit_security_least unit_security.sh ${_pb_sd}/panelbridge@.service 1.5)
pb_systemd_test(systemd_unit_security_web_save unit_with_dropin_security.sh ${_pb_sd}/panelbridge@.service
                ${_pb_sd}/web-save.conf 1.5)
pb_systemd_test(systemd_unit_security_hid_hotplug unit_with_dropin_security.sh ${_pb_sd}/panelbridge@.service
                ${_pb_sd}/hid-hotplug.conf 1.5)
pb_systemd_test(systemd_unit_security_can unit_with_dropin_security.sh ${_pb_sd}/panelbridge@.service
                ${_pb_sd}/can.conf 1.6)
# systemd-sysusers creates the user, its group and the dialout membership in a scratch root.
pb_systemd_test(systemd_sysusers_creates_user sysusers.sh ${_pb_sd}/panelbridge.sysusers)
# The udev rules, the sysusers file and the unit agree on one group, with 0660 nodes.
pb_systemd_test(systemd_udev_rules_grant_group udev_rules.sh ${_pb_sd})
# `cmake --install` into a DESTDIR: the layout, the prefix-rewritten ExecStart, and
# systemd-analyze verify on the installed unit. Needs the panelbridge binary built.
pb_systemd_test(systemd_install_layout_and_verify install_verify.sh ${CMAKE_BINARY_DIR})
set_tests_properties(systemd_install_layout_and_verify PROPERTIES LABELS "systemd;install")
# cpack -G DEB into a temp dir, then dpkg-deb -c/-I/-e. Needs the whole build complete (cpack's
# preinstall step would otherwise build what is missing).
pb_systemd_test(systemd_deb_package deb_package.sh ${CMAKE_BINARY_DIR})
set_tests_properties(systemd_deb_package PROPERTIES LABELS "systemd;package" TIMEOUT 600
                     RESOURCE_LOCK pb_cpack)
