# `panelbridge eval` run as a process: output, exit codes, messages.
pb_test(NAME test_eval_command SOURCES test_eval_command.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_eval_command PRIVATE PB_PANELBRIDGE="$<TARGET_FILE:panelbridge>")
add_dependencies(test_eval_command panelbridge)
