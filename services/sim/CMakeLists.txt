# The DDS-free simulation core: inchworm bodies, the swarm transport seam with its in-process
# implementation, and the lockstep mission runner.
add_library(swarmtwin_simcore
  in_process_transport.cpp in_process_transport.hpp
  inchworm_body.cpp inchworm_body.hpp
  mission.cpp mission.hpp
  swarm_transport.cpp swarm_transport.hpp)
add_library(swarmtwin::simcore ALIAS swarmtwin_simcore)
target_include_directories(swarmtwin_simcore PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmtwin_simcore
  PUBLIC swarmtwin::controller swarmtwin::field swarmtwin::coverage swarmtwin::surface
         swarmtwin::common
  PRIVATE swarmtwin::warnings Threads::Threads)

# --- DDS host (lead) ---
# The simulated swarm over DDS: conversions to the wire types, the DDS transport, and the
# swarmtwin-sim executable (JSON only here, for the result file).
add_library(swarmtwin_sim_dds
  dds_conversions.cpp dds_conversions.hpp
  dds_transport.cpp dds_transport.hpp
  result_json.cpp result_json.hpp)
add_library(swarmtwin::sim_dds ALIAS swarmtwin_sim_dds)
target_link_libraries(swarmtwin_sim_dds
  PUBLIC swarmtwin::simcore swarmtwin::dds nlohmann_json::nlohmann_json
  PRIVATE swarmtwin::warnings)

add_executable(swarmtwin-sim sim_main.cpp)
target_link_libraries(swarmtwin-sim PRIVATE swarmtwin::sim_dds swarmtwin::scenario CLI11::CLI11
  swarmtwin::warnings)
