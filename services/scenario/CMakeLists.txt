# The strict JSON scenario loader: the only place besides clients where JSON is parsed.
# It fills the params of simcore (body, mission), so it links simcore (see the root
# dependency-order comment: scenario sits above simcore in the link graph).
add_library(swarmtwin_scenario scenario.cpp scenario.hpp)
add_library(swarmtwin::scenario ALIAS swarmtwin_scenario)
target_include_directories(swarmtwin_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmtwin_scenario
  PUBLIC swarmtwin::simcore swarmtwin::controller swarmtwin::field swarmtwin::surface
         swarmtwin::coverage swarmtwin::common swarmtwin::shell_field
  PRIVATE nlohmann_json::nlohmann_json swarmtwin::warnings)
