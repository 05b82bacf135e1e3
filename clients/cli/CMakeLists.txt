# The operator CLI `swarmtwin`: a library with every command (so tests can call the pure parts)
# and the executable around it.
add_library(swarmtwin_cli_core STATIC
  commands.cpp commands.hpp
  heat_map.cpp heat_map.hpp
  history_twin.cpp history_twin.hpp
  inbox.hpp
  operations.cpp operations.hpp
  replay.cpp replay.hpp
  report.cpp report.hpp
  surface_svg.cpp surface_svg.hpp
  text_table.cpp text_table.hpp
  tile_check.cpp tile_check.hpp
  twin_client.cpp twin_client.hpp
  watch.cpp
  wire_json.cpp wire_json.hpp)
add_library(swarmtwin::cli_core ALIAS swarmtwin_cli_core)
target_link_libraries(swarmtwin_cli_core
  PUBLIC swarmtwin::common swarmtwin::dds swarmtwin::wire swarmtwin::history swarmtwin::scenario swarmtwin::sim_result swarmtwin::coverage
    nlohmann_json::nlohmann_json
  PRIVATE swarmtwin::warnings)

add_executable(swarmtwin_cli main.cpp)
set_target_properties(swarmtwin_cli PROPERTIES OUTPUT_NAME swarmtwin)
target_link_libraries(swarmtwin_cli PRIVATE swarmtwin::cli_core CLI11::CLI11 swarmtwin::warnings)
