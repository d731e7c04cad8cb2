# tests/daemon/<unit>/: one folder per daemon unit, each with its own CMakeLists.txt.
pb_add_subdirectories()
