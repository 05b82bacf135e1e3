# Unit tests of services/ (socket-free), one folder per source folder.
swarmtwin_add_unit_test(surface_test SOURCES geometry/surface_test.cpp LIBS swarmtwin::geometry)
# The .ot round-trip test reads the file back with OctoMap's own reader.
swarmtwin_add_unit_test(coverage_map_test SOURCES coverage/coverage_map_test.cpp
  LIBS swarmtwin::coverage swarmtwin::octomap)

swarmtwin_add_unit_test(levy_walk_test SOURCES controller/levy_walk_test.cpp LIBS swarmtwin::controller)
swarmtwin_add_unit_test(pso_test SOURCES controller/pso_test.cpp LIBS swarmtwin::controller)
swarmtwin_add_unit_test(motion_test SOURCES controller/motion_test.cpp LIBS swarmtwin::controller)
swarmtwin_add_unit_test(potential_field_test SOURCES controller/potential_field_test.cpp
  LIBS swarmtwin::controller)
swarmtwin_add_unit_test(directed_walk_test SOURCES controller/directed_walk_test.cpp
  LIBS swarmtwin::controller)
swarmtwin_add_unit_test(peak_bracket_test SOURCES controller/peak_bracket_test.cpp
  LIBS swarmtwin::controller)
swarmtwin_add_unit_test(path_planner_test SOURCES controller/path_planner_test.cpp
  LIBS swarmtwin::controller)
swarmtwin_add_unit_test(controller_test SOURCES controller/controller_test.cpp
  LIBS swarmtwin::controller)
swarmtwin_add_unit_test(parameters_test SOURCES controller/parameters_test.cpp
  LIBS swarmtwin::controller)
target_compile_definitions(parameters_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

swarmtwin_add_unit_test(vibration_field_test SOURCES world/vibration_field_test.cpp LIBS swarmtwin::world)
swarmtwin_add_unit_test(inchworm_body_test SOURCES world/inchworm_body_test.cpp LIBS swarmtwin::world)

swarmtwin_add_unit_test(site_test SOURCES scenario/site_test.cpp LIBS swarmtwin::site)
target_compile_definitions(site_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(common)
add_subdirectory(dds)

swarmtwin_add_unit_test(in_process_transport_test SOURCES sim/in_process_transport_test.cpp
  LIBS swarmtwin::simcore)
swarmtwin_add_unit_test(mission_test SOURCES sim/mission_test.cpp LIBS swarmtwin::simcore)
swarmtwin_add_unit_test(scenario_test SOURCES sim/scenario_test.cpp LIBS swarmtwin::scenario)
swarmtwin_add_unit_test(sim_result_test SOURCES sim/sim_result_test.cpp
  LIBS swarmtwin::sim_result swarmtwin::sim_dds)
target_compile_definitions(scenario_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(experiments)
swarmtwin_add_unit_test(shell_solver_test SOURCES world/shell_solver_test.cpp
  LIBS swarmtwin::world)
swarmtwin_add_unit_test(shell_field_test SOURCES world/shell_field_test.cpp
  LIBS swarmtwin::world swarmtwin::scenario)
target_compile_definitions(shell_field_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
swarmtwin_add_unit_test(shell_obstacle_test SOURCES world/shell_obstacle_test.cpp
  LIBS swarmtwin::world)
swarmtwin_add_unit_test(sweep_test SOURCES controller/sweep_test.cpp LIBS swarmtwin::controller)
swarmtwin_add_unit_test(declared_field_test SOURCES controller/declared_field_test.cpp LIBS swarmtwin::controller)
swarmtwin_add_unit_test(declaration_policy_test SOURCES controller/declaration_policy_test.cpp
  LIBS swarmtwin::controller)
swarmtwin_add_unit_test(paper_walk_test SOURCES controller/paper_walk_test.cpp LIBS swarmtwin::controller)
swarmtwin_add_unit_test(sweep_walk_test SOURCES controller/sweep_walk_test.cpp LIBS swarmtwin::controller)

swarmtwin_add_unit_test(wire_test SOURCES wire/wire_test.cpp LIBS swarmtwin::wire)
# The merge tests write pruned and stale trees with OctoMap itself.
swarmtwin_add_unit_test(region_shards_test SOURCES coverage/region_shards_test.cpp
  LIBS swarmtwin::coverage swarmtwin::octomap)
swarmtwin_add_unit_test(shard_status_test SOURCES wire/shard_status_test.cpp LIBS swarmtwin::wire)

swarmtwin_add_unit_test(mcap_test SOURCES mcap/mcap_test.cpp LIBS swarmtwin::mcap)
