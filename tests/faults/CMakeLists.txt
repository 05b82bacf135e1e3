# The fault tier: packet loss, partitions, crashes, full disks, dead robots and overload, each
# inside a private network namespace (tests/isolated.sh), bounded in time. Longer variants of the
# same tests: scripts/soak (RELIABILITY.md).
add_library(swarmtwin_test_faults STATIC fault_support.cpp fault_support.hpp)
target_link_libraries(swarmtwin_test_faults PUBLIC swarmtwin::test_twin_client swarmtwin::test_support
  nlohmann_json::nlohmann_json PRIVATE swarmtwin::warnings)
target_compile_definitions(swarmtwin_test_faults PUBLIC
  SWARMTWIN_BINARY_DIR="${PROJECT_BINARY_DIR}" SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

swarmtwin_add_isolated_test(fault_loss_test LABEL faults TIMEOUT 600
  SOURCES loss_test.cpp
  LIBS swarmtwin_test_faults swarmtwin::scenario)
add_dependencies(fault_loss_test swarmtwin-twin swarmtwin_bench_loadgen)
add_dependencies(fault_loss_test swarmtwin-sim)

swarmtwin_add_isolated_test(fault_crash_test LABEL faults TIMEOUT 600
  SOURCES crash_test.cpp
  LIBS swarmtwin_test_faults swarmtwin::scenario swarmtwin::sim_result)
add_dependencies(fault_crash_test swarmtwin-twin swarmtwin-sim)

swarmtwin_add_isolated_test(fault_disk_test LABEL faults TIMEOUT 600
  SOURCES disk_test.cpp
  LIBS swarmtwin_test_faults swarmtwin::scenario swarmtwin::twin_model)
add_dependencies(fault_disk_test swarmtwin-twin swarmtwin-sim)

swarmtwin_add_isolated_test(fault_dead_robot_test LABEL faults TIMEOUT 600
  SOURCES dead_robot_test.cpp
  LIBS swarmtwin_test_faults swarmtwin::scenario)
add_dependencies(fault_dead_robot_test swarmtwin-twin swarmtwin-sim)

swarmtwin_add_isolated_test(fault_partition_test LABEL faults TIMEOUT 600
  SOURCES partition_test.cpp
  LIBS swarmtwin_test_faults swarmtwin::scenario swarmtwin::sim_result)
add_dependencies(fault_partition_test swarmtwin-twin swarmtwin-sim swarmtwin_bench_loadgen)

swarmtwin_add_isolated_test(fault_overload_test LABEL faults TIMEOUT 600
  SOURCES overload_test.cpp
  LIBS swarmtwin_test_faults)
add_dependencies(fault_overload_test swarmtwin-twin swarmtwin_bench_loadgen)

swarmtwin_add_isolated_test(fault_restart_loop_test LABEL faults TIMEOUT 900
  SOURCES restart_loop_test.cpp
  LIBS swarmtwin_test_faults swarmtwin::scenario)
add_dependencies(fault_restart_loop_test swarmtwin-twin swarmtwin-sim swarmtwin-gateway)

if(TARGET swarmtwin_cyclone_client)
  swarmtwin_add_isolated_test(fault_cyclone_loss_test LABEL faults TIMEOUT 300
    SOURCES cyclone_loss_test.cpp
    LIBS swarmtwin_test_faults swarmtwin::scenario)
  add_dependencies(fault_cyclone_loss_test swarmtwin-twin swarmtwin_cyclone_client)
  target_compile_definitions(fault_cyclone_loss_test PRIVATE
    SWARMTWIN_CYCLONE_CLIENT="$<TARGET_FILE:swarmtwin_cyclone_client>")
endif()

swarmtwin_add_isolated_test(fault_discovery_slots_test LABEL faults TIMEOUT 120
  SOURCES discovery_slots_test.cpp
  LIBS swarmtwin_test_faults)
add_dependencies(fault_discovery_slots_test swarmtwin-twin)
