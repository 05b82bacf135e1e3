# The multi-host tier: the test bed (testbed.sh), the discovery benchmark's probe, and the
# multihost ctest label (a twin, a simulated swarm and the CLI on three hosts of the bed).

# One process of the discovery benchmark (discovery_bench.sh): P participants, bounded waits.
add_executable(swarmtwin_discovery_probe discovery_probe.cpp)
set_target_properties(swarmtwin_discovery_probe PROPERTIES OUTPUT_NAME swarmtwin-discovery-probe)
target_link_libraries(swarmtwin_discovery_probe PRIVATE swarmtwin::dds CLI11::CLI11 swarmtwin::warnings)

# The multihost tier: a mission with the twin, the swarm and the CLI on three hosts of the bed,
# with simple discovery and with the Discovery Server (needs root for the namespaces).
add_executable(multihost_mission_test mission_test.cpp)
target_link_libraries(multihost_mission_test PRIVATE swarmtwin::test_twin_client swarmtwin::test_support
  swarmtwin::scenario nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main swarmtwin::warnings)
target_compile_definitions(multihost_mission_test PRIVATE
  SWARMTWIN_BINARY_DIR="${PROJECT_BINARY_DIR}" SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(multihost_mission_test swarmtwin-twin swarmtwin-sim swarmtwin_cli)
add_test(NAME multihost_mission
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/testbed.sh --hosts 3 -- $<TARGET_FILE:multihost_mission_test>)
# testbed.sh exits 77 where it cannot build namespaces (not root): a skip, which fails scripts/test.
set_tests_properties(multihost_mission PROPERTIES LABELS multihost TIMEOUT 180 SKIP_RETURN_CODE 77
  SKIP_REGULAR_EXPRESSION "${SWARMTWIN_GTEST_SKIPPED}")

# The measured inputs for sharding the twin (SCALE.md): map build, memory, observe and merge
# costs by patch size, and the boundary share of region strips. Prints tables.
add_executable(swarmtwin_shard_inputs shard_inputs.cpp)
set_target_properties(swarmtwin_shard_inputs PROPERTIES OUTPUT_NAME swarmtwin-shard-inputs)
target_link_libraries(swarmtwin_shard_inputs PRIVATE swarmtwin::coverage swarmtwin::geometry swarmtwin::warnings)

# A twin sharded by region on two hosts, the swarm (24 robots) and the CLI on a third; one shard
# killed and restarted mid-mission.
add_executable(multihost_shard_test shard_test.cpp)
target_link_libraries(multihost_shard_test PRIVATE swarmtwin::test_twin_client swarmtwin::test_support
  swarmtwin::scenario nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main swarmtwin::warnings)
target_compile_definitions(multihost_shard_test PRIVATE
  SWARMTWIN_BINARY_DIR="${PROJECT_BINARY_DIR}" SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(multihost_shard_test swarmtwin-twin swarmtwin-sim swarmtwin_cli)
add_test(NAME multihost_shards
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/testbed.sh --hosts 3 -- $<TARGET_FILE:multihost_shard_test>)
set_tests_properties(multihost_shards PROPERTIES LABELS multihost TIMEOUT 300 SKIP_RETURN_CODE 77
  SKIP_REGULAR_EXPRESSION "${SWARMTWIN_GTEST_SKIPPED}")
