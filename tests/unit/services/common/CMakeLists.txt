swarmtwin_add_unit_test(command_line_test SOURCES command_line_test.cpp
  LIBS swarmtwin::common CLI11::CLI11)
target_compile_definitions(command_line_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
swarmtwin_add_unit_test(atomic_file_test SOURCES atomic_file_test.cpp LIBS swarmtwin::common)
