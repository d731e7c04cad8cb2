# OBJ8 animation engine (rules R0-R10 of shared/design/animation-semantics.md).
pb_test(NAME test_obj8
  SOURCES
    test_number.cpp
    test_line_scanner.cpp
    test_parser.cpp
    test_parser_errors.cpp
    test_bad_input.cpp
    test_key_table.cpp
    test_seed_cases.cpp
    test_visibility.cpp
    test_transforms.cpp
    test_incremental.cpp
    test_select_block.cpp
    test_properties.cpp
    test_corpus.cpp
    test_model_append.cpp
    test_motion.cpp
    test_rotation_query.cpp
  LIBS pb_core)

# Replaces the global operator new, so it is a program of its own.
pb_test(NAME test_obj8_no_allocation SOURCES test_no_allocation.cpp LIBS pb_core)
