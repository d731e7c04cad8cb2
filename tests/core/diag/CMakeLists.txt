# core/diag: diagnostics and the gcc-style rendering `check` prints.
pb_test(NAME test_diag_render SOURCES test_render.cpp LIBS pb_core)
pb_test(NAME test_plural SOURCES test_plural.cpp LIBS pb_core)
