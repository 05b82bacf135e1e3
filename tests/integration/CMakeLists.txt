add_executable(dds_peer dds_peer.cpp dds_samples.hpp)
target_link_libraries(dds_peer PRIVATE swarmtwin::dds swarmtwin::warnings)

swarmtwin_add_isolated_test(dds_roundtrip_test LABEL integration TIMEOUT 180
  SOURCES dds_roundtrip_test.cpp
  LIBS swarmtwin::dds swarmtwin::test_support)
add_dependencies(dds_roundtrip_test dds_peer)

swarmtwin_add_isolated_test(twin_sim_test LABEL integration TIMEOUT 600
  SOURCES twin_sim_test.cpp
  LIBS swarmtwin::test_twin_client swarmtwin::test_support swarmtwin::scenario)
add_dependencies(twin_sim_test swarmtwin-twin swarmtwin-sim)

swarmtwin_add_isolated_test(twin_service_test LABEL integration TIMEOUT 300
  SOURCES twin_service_test.cpp
  LIBS swarmtwin::test_twin_client swarmtwin::test_support swarmtwin::scenario)
add_dependencies(twin_service_test swarmtwin-twin swarmtwin-sim)
swarmtwin_add_isolated_test(cli_test LABEL integration TIMEOUT 300
  SOURCES cli_test.cpp
  LIBS swarmtwin::cli_core swarmtwin::test_support)
add_dependencies(cli_test swarmtwin_cli swarmtwin-twin)
swarmtwin_add_isolated_test(foreign_writer_test LABEL integration TIMEOUT 180
  SOURCES foreign_writer_test.cpp
  LIBS swarmtwin::test_twin_client swarmtwin::test_support swarmtwin::scenario)
add_dependencies(foreign_writer_test swarmtwin-twin)
swarmtwin_add_isolated_test(query_client_test LABEL integration TIMEOUT 120
  SOURCES query_client_test.cpp
  LIBS swarmtwin::dds swarmtwin::test_support)
# Every program's command line as a real process: subcommand suggestions, the shared exit codes.
swarmtwin_add_isolated_test(exit_codes_test LABEL integration TIMEOUT 120
  SOURCES exit_codes_test.cpp
  LIBS swarmtwin::common swarmtwin::test_support)
add_dependencies(exit_codes_test swarmtwin_cli swarmtwin-twin swarmtwin-sim swarmtwin-gateway swarmtwin-recorder
  swarmtwin-field swarmtwin_campaign)
