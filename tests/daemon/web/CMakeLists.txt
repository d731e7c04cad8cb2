# The web console: its access rules and token file (unit), and the server against the real
# binary (integration: Beast clients over 127.0.0.1; a headless Chromium driven over the
# DevTools protocol, skipped only where chromium is not installed).
pb_test(NAME test_web_access SOURCES test_web_access.cpp LIBS pb_web)
