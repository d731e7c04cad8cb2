# The web console: its access rules and token file (unit), and the server against the real
# binary (integration: Beast clients over 127.0.0.1; a headless Chromium driven over the
# DevTools protocol, skipped only where chromium is not installed).
pb_test(NAME test_web_access SOURCES test_web_access.cpp LIBS pb_web)
# The Beast clients of the tests and the benchmark, compiled once.
add_library(pb_web_test_client STATIC web_client.cpp)
target_include_directories(pb_web_test_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pb_web_test_client PUBLIC pb_web)
pb_test(NAME test_web_console SOURCES test_web_console.cpp LIBS pb_web_test_client pb_recording_check LABELS integration
        TIMEOUT 300)
add_dependencies(test_web_console panelbridge)
target_include_directories(test_web_console PRIVATE ${CMAKE_SOURCE_DIR}/tests/links/mqtt)  # the broker harness
pb_test(NAME test_web_test_mode SOURCES test_web_test_mode.cpp LIBS pb_web_test_client pb_recording_check LABELS integration
        TIMEOUT 300)
add_dependencies(test_web_test_mode panelbridge)
# The test mode's holders and its 60 s idle rule, with made-up times.
pb_test(NAME test_console_test_owners SOURCES test_console_test_owners.cpp LIBS pb_daemon)
# A page's WebSocket messages read and checked (daemon/console_message).
pb_test(NAME test_console_message SOURCES test_console_message.cpp LIBS pb_daemon)
# The console in a real browser (headless Chromium over the DevTools protocol); skipped with the
# reason where chromium is not installed. Its last view is docs/console.png
# (scripts/console-screenshot.sh).
# Not pb_test: gtest_discover_tests keeps one label only, this test has two (ctest -L browser,
# and it is an integration test too).
if(PB_UNIT_TESTS)  # see pb_test (cmake/Rooms.cmake)
  add_executable(test_web_browser test_web_browser.cpp devtools_client.cpp)
  set_target_properties(test_web_browser PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(test_web_browser PRIVATE pb_web_test_client GTest::gtest_main)
  target_include_directories(test_web_browser PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(test_web_browser PRIVATE PB_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PB_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(test_web_browser panelbridge)
  add_test(NAME BrowserTest.ConsoleInHeadlessChromium COMMAND test_web_browser)
  set_tests_properties(BrowserTest.ConsoleInHeadlessChromium PROPERTIES LABELS "integration;browser" TIMEOUT 600
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endif()
# The panel's web: section across reloads: kept, restarted, closed, opened again.
pb_test(NAME test_web_reload SOURCES test_web_reload.cpp LIBS pb_web_test_client LABELS integration TIMEOUT 300)
add_dependencies(test_web_reload panelbridge)
