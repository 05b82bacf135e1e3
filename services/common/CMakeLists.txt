add_library(swarmtwin_common error.cpp error.hpp id.hpp control_state.hpp mission_command.hpp
  reject_reason.hpp
  xml.cpp xml.hpp)
add_library(swarmtwin::common ALIAS swarmtwin_common)
target_include_directories(swarmtwin_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmtwin_common PRIVATE swarmtwin::warnings)
