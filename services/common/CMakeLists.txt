add_library(swarmtwin_common error.cpp error.hpp id.hpp control_state.hpp mission_command.hpp
  reject_reason.hpp exit_codes.hpp
  xml.cpp xml.hpp)
add_library(swarmtwin::common ALIAS swarmtwin_common)
target_include_directories(swarmtwin_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmtwin_common PRIVATE swarmtwin::warnings)

# The command line of every program: CLI11 parsing, the usage exit code, subcommand suggestions.
add_library(swarmtwin_command_line command_line.cpp command_line.hpp)
add_library(swarmtwin::command_line ALIAS swarmtwin_command_line)
target_link_libraries(swarmtwin_command_line PUBLIC swarmtwin::common PRIVATE CLI11::CLI11 swarmtwin::warnings)
