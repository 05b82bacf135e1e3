# Whole missions, in process (no DDS): the paper's scenarios end to end.
add_executable(inprocess_mission_test inprocess_mission_test.cpp)
target_link_libraries(inprocess_mission_test PRIVATE swarmtwin::scenario GTest::gtest
  GTest::gtest_main swarmtwin::warnings)
target_compile_definitions(inprocess_mission_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME inprocess_mission_test COMMAND inprocess_mission_test)
set_tests_properties(inprocess_mission_test PROPERTIES LABELS e2e TIMEOUT 120
  SKIP_REGULAR_EXPRESSION "${SWARMTWIN_GTEST_SKIPPED}")

swarmtwin_add_isolated_test(dds_mission_test LABEL e2e TIMEOUT 900
  SOURCES dds_mission_test.cpp
  LIBS swarmtwin::test_twin_client swarmtwin::test_support swarmtwin::scenario swarmtwin::sim_dds
    swarmtwin::sim_result swarmtwin::experiments)
add_dependencies(dds_mission_test swarmtwin-twin swarmtwin-sim)
swarmtwin_add_isolated_test(mission_script_test LABEL e2e TIMEOUT 900
  SOURCES mission_script_test.cpp
  LIBS swarmtwin::scenario swarmtwin::coverage nlohmann_json::nlohmann_json swarmtwin::test_support)
add_dependencies(mission_script_test swarmtwin_cli swarmtwin-twin swarmtwin-sim swarmtwin-recorder)
