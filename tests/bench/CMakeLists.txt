# What the tests need from this folder is built with the tests: the load generator (the fault
# tier's loss, partition and overload tests and the multihost scripts drive it) and the campaign's
# DDS check. The benchmark programs (SWARMTWIN_BUILD_BENCHMARKS) print tables and never pass or
# fail on timing.

# The load generator: plays many robots publishing sample batches; measures any receiver that
# answers the STATUS query.
add_executable(swarmtwin_bench_loadgen loadgen.cpp bench_stats.hpp)
set_target_properties(swarmtwin_bench_loadgen PROPERTIES OUTPUT_NAME swarmtwin-loadgen)
target_link_libraries(swarmtwin_bench_loadgen PRIVATE swarmtwin::sim_dds swarmtwin::scenario
  CLI11::CLI11 nlohmann_json::nlohmann_json swarmtwin::warnings)

# The campaign's in-process trials are the missions a DDS run gives: swarmtwin-campaign reruns the
# first seed with swarmtwin-sim (robots over Fast DDS, in a private namespace) and exits 3 on any
# difference in the time to threshold or a source's found / error / time.
add_test(NAME campaign_dds_check
  COMMAND ${SWARMTWIN_ISOLATED} $<TARGET_FILE:swarmtwin_campaign>
    --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/scenario-1-short.json --trials 1 --seed0 3
    --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/campaign-dds-check --dds-check $<TARGET_FILE:swarmtwin-sim>)
set_tests_properties(campaign_dds_check PROPERTIES LABELS e2e TIMEOUT 300)

if(SWARMTWIN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)

  add_executable(swarmtwin_bench_coverage coverage_stamp_bench.cpp)
  target_link_libraries(swarmtwin_bench_coverage PRIVATE
    swarmtwin::coverage benchmark::benchmark benchmark::benchmark_main swarmtwin::warnings)
  target_compile_features(swarmtwin_bench_coverage PRIVATE cxx_std_20)

  # The sharded export's merge against one map's WriteOt (SCALE.md, scripts/bench merge).
  add_executable(swarmtwin_bench_merge merge_ot_bench.cpp)
  target_link_libraries(swarmtwin_bench_merge PRIVATE swarmtwin::coverage swarmtwin::octomap swarmtwin::warnings)
  target_compile_features(swarmtwin_bench_merge PRIVATE cxx_std_20)

  # The baseline receiver: the twin's readers without the twin.
  add_executable(swarmtwin_bench_raw_sink raw_sink.cpp)
  set_target_properties(swarmtwin_bench_raw_sink PROPERTIES OUTPUT_NAME swarmtwin-raw-sink)
  target_link_libraries(swarmtwin_bench_raw_sink PRIVATE swarmtwin::dds CLI11::CLI11 swarmtwin::warnings)

  # The driver: starts twin, sink, load generator, ddsperf and the simulator; prints the tables.
  add_executable(swarmtwin_bench_dds dds_bench.cpp bench_stats.hpp)
  set_target_properties(swarmtwin_bench_dds PROPERTIES OUTPUT_NAME swarmtwin-bench-dds)
  target_link_libraries(swarmtwin_bench_dds PRIVATE swarmtwin::test_support swarmtwin::simcore
    swarmtwin::scenario swarmtwin::dds CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads swarmtwin::warnings)
  target_compile_definitions(swarmtwin_bench_dds PRIVATE
    SWARMTWIN_BINARY_DIR="${PROJECT_BINARY_DIR}" SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(swarmtwin_bench_dds swarmtwin_bench_loadgen swarmtwin_bench_raw_sink swarmtwin-twin
    swarmtwin-sim)

  # A recording read back: offline replay, seek points, the model at T (BENCHMARKS.md h.).
  add_executable(swarmtwin_bench_history history_bench.cpp)
  set_target_properties(swarmtwin_bench_history PROPERTIES OUTPUT_NAME swarmtwin-bench-history)
  target_link_libraries(swarmtwin_bench_history PRIVATE swarmtwin::twin_history swarmtwin::site
    CLI11::CLI11 nlohmann_json::nlohmann_json swarmtwin::warnings)
  add_dependencies(swarmtwin_bench_dds swarmtwin_bench_history swarmtwin-recorder swarmtwin_cli)

  # Everything scripts/bench builds (the gateway and the CLI for gateway_bench.mjs).
  add_custom_target(swarmtwin_benchmarks DEPENDS swarmtwin_bench_dds swarmtwin_bench_coverage swarmtwin_bench_merge swarmtwin-gateway swarmtwin_cli)
endif()
