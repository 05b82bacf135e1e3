# command_line.cpp is the one source that compiles CLI11 (header-only): every program links this
# target already, so each gets the shared parse and exit codes without a target of its own.
add_library(swarmtwin_common atomic_file.cpp atomic_file.hpp
  error.cpp error.hpp id.hpp control_state.hpp mission_command.hpp
  range.hpp reject_reason.hpp exit_codes.hpp command_line.cpp command_line.hpp
  xml.cpp xml.hpp)
add_library(swarmtwin::common ALIAS swarmtwin_common)
target_include_directories(swarmtwin_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmtwin_common PRIVATE CLI11::CLI11 swarmtwin::warnings)
