add_executable(dds_peer dds_peer.cpp dds_samples.hpp)
target_link_libraries(dds_peer PRIVATE swarmtwin::dds swarmtwin::warnings)

swarmtwin_add_isolated_test(dds_roundtrip_test LABEL integration TIMEOUT 180
  SOURCES dds_roundtrip_test.cpp
  LIBS swarmtwin::dds swarmtwin::test_support)
add_dependencies(dds_roundtrip_test dds_peer)
