# Unit tests of the controller, the simulation core and the scenario loader (socket-free).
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

swarmtwin_add_unit_test(inchworm_body_test SOURCES sim/inchworm_body_test.cpp LIBS swarmtwin::simcore)
swarmtwin_add_unit_test(in_process_transport_test SOURCES sim/in_process_transport_test.cpp
  LIBS swarmtwin::simcore)
swarmtwin_add_unit_test(mission_test SOURCES sim/mission_test.cpp LIBS swarmtwin::simcore)

swarmtwin_add_unit_test(scenario_test SOURCES scenario/scenario_test.cpp LIBS swarmtwin::scenario)
target_compile_definitions(scenario_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
swarmtwin_add_unit_test(sweep_test SOURCES controller/sweep_test.cpp LIBS swarmtwin::controller)
