# tests/config: the panel file (config/) and what `panelbridge check` adds to it (device
# settings, channel binding), the named fixtures in fixtures/, the example panels, and the
# JSON Schema (config/panel.schema.json) against all of them.
set(_pb_config_units test_yaml_reader test_yaml_syntax test_yaml_edit test_web_reader test_panel_loader test_panel_file
                      test_inputs_reader test_animations_reader test_outputs_reader test_text_outputs_reader
                      test_yaml_limits test_panel_limits test_aircraft_reader)
foreach(unit IN LISTS _pb_config_units)
  pb_test(NAME ${unit} SOURCES ${unit}.cpp LIBS pb_config)
endforeach()
# Loading plus PanelRuntime::build: the driver families read their settings and bind channels.
pb_test(NAME test_channel_binding SOURCES test_channel_binding.cpp LIBS pb_daemon)
pb_test(NAME test_fixtures SOURCES test_fixtures.cpp LIBS pb_daemon)
# The key tables: every key read from a valid panel, the schema and the README written from them.
pb_test(NAME test_key_tables SOURCES test_key_tables.cpp LIBS pb_daemon)
# What `check` adds: ids in hex, the warnings, the datarefs against X-Plane's DataRefs.txt.
foreach(unit test_hex_ids test_check_warnings test_check_datarefs)
  pb_test(NAME ${unit} SOURCES ${unit}.cpp LIBS pb_daemon)
endforeach()
# README.md: its panels pass check, its outputs are check's, its key reference is generated.
pb_test(NAME test_readme SOURCES test_readme.cpp LIBS pb_daemon)
foreach(unit test_check_datarefs test_readme)
  target_compile_definitions(${unit} PRIVATE PB_PANELBRIDGE="$<TARGET_FILE:panelbridge>")
  add_dependencies(${unit} panelbridge)
endforeach()
# The executable itself.
foreach(unit test_check_command test_examples)
  pb_test(NAME ${unit} SOURCES ${unit}.cpp)
  target_compile_definitions(${unit} PRIVATE PB_PANELBRIDGE="$<TARGET_FILE:panelbridge>")
  add_dependencies(${unit} panelbridge)
endforeach()
add_custom_target(pb_config_tests DEPENDS ${_pb_config_units} test_channel_binding test_fixtures test_check_command
                                          test_examples test_key_tables test_hex_ids test_check_warnings
                                          test_check_datarefs test_readme)

# The schema: Debian's python3 with python3-yaml and python3-jsonschema (scripts/packages.txt).
# HINTS first: a python3 earlier on PATH (pyenv, a venv) may lack the Debian packages. Without
# them it skips (77), in CI it fails (tests/support/skip_or_fail.sh).
find_program(PB_SYSTEM_PYTHON3 python3 HINTS /usr/bin)
if(PB_SYSTEM_PYTHON3)
  add_test(NAME panel_schema
           COMMAND sh ${CMAKE_SOURCE_DIR}/tests/support/skip_or_fail.sh
                   ${PB_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_schema.py
                   ${CMAKE_SOURCE_DIR}/config/panel.schema.json ${CMAKE_SOURCE_DIR}/config/examples
                   ${CMAKE_CURRENT_SOURCE_DIR}/fixtures $<TARGET_FILE:panelbridge>)
  set_tests_properties(panel_schema PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
