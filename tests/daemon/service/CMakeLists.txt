# The notifier and the logger: real AF_UNIX datagrams and a real stderr fd, no mocks.
pb_test(NAME test_notifier SOURCES test_notifier.cpp LIBS pb_daemon)
pb_test(NAME test_log SOURCES test_log.cpp LIBS pb_daemon)
# The built daemon end to end (spawns build/bin/panelbridge on config/examples/demo.yaml).
pb_test(NAME test_daemon_notify SOURCES test_daemon_notify.cpp LABELS integration TIMEOUT 120)
add_dependencies(test_daemon_notify panelbridge)
