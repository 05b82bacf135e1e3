# The coverage certainty map every replica uses (robots, twin, clients) and its .ot format.
# OctoMap stays private: no octomap type appears in coverage_map.hpp.
add_library(swarmtwin_coverage coverage_map.cpp coverage_map.hpp coverage_map_impl.hpp coverage_cells.cpp
  coverage_queries.cpp coverage_ot.cpp region_shards.cpp region_shards.hpp)
add_library(swarmtwin::coverage ALIAS swarmtwin_coverage)
target_link_libraries(swarmtwin_coverage
  PUBLIC swarmtwin::geometry
  PRIVATE swarmtwin::octomap swarmtwin::warnings)
