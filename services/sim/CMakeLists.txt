# The DDS-free simulation core: the swarm transport seam with its in-process implementation and
# the lockstep mission runner.
add_library(swarmtwin_simcore
  in_process_transport.cpp in_process_transport.hpp
  mission.cpp mission.hpp
  swarm_transport.cpp swarm_transport.hpp)
add_library(swarmtwin::simcore ALIAS swarmtwin_simcore)
target_link_libraries(swarmtwin_simcore
  PUBLIC swarmtwin::controller swarmtwin::world swarmtwin::coverage swarmtwin::geometry
         swarmtwin::common
  PRIVATE swarmtwin::warnings Threads::Threads)

# The one reader of the simulator's result file (result_json.hpp writes it): JSON, no simulator.
add_library(swarmtwin_sim_result sim_result.cpp sim_result.hpp)
add_library(swarmtwin::sim_result ALIAS swarmtwin_sim_result)
target_link_libraries(swarmtwin_sim_result
  PUBLIC swarmtwin::geometry swarmtwin::common nlohmann_json::nlohmann_json
  PRIVATE swarmtwin::warnings)

# The simulator's view of a scenario file: the mission site plus field, sensor, robots,
# controller and mission limits (strict JSON; JSON stays private).
add_library(swarmtwin_scenario scenario.cpp scenario.hpp)
add_library(swarmtwin::scenario ALIAS swarmtwin_scenario)
target_link_libraries(swarmtwin_scenario
  PUBLIC swarmtwin::site swarmtwin::simcore
  PRIVATE nlohmann_json::nlohmann_json swarmtwin::warnings)

# The simulated swarm over DDS: conversions to the wire types, the DDS transport, and the
# swarmtwin-sim executable (JSON only here, for the result file).
add_library(swarmtwin_sim_dds
  dds_transport.cpp dds_transport.hpp
  result_json.cpp result_json.hpp)
add_library(swarmtwin::sim_dds ALIAS swarmtwin_sim_dds)
target_link_libraries(swarmtwin_sim_dds
  PUBLIC swarmtwin::simcore swarmtwin::wire nlohmann_json::nlohmann_json
  PRIVATE swarmtwin::warnings)

add_executable(swarmtwin-sim sim_main.cpp)
target_link_libraries(swarmtwin-sim PRIVATE swarmtwin::sim_dds swarmtwin::scenario CLI11::CLI11
  swarmtwin::warnings)

# swarmtwin-field: a scenario's sources -> a gridded field file of the shell solver
# (services/world/shell_field.hpp), which any scenario can then use as field.model "gridded".
add_executable(swarmtwin-field field_main.cpp)
target_link_libraries(swarmtwin-field PRIVATE swarmtwin::scenario CLI11::CLI11 swarmtwin::warnings)
