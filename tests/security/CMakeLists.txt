# DDS Security: the identity binding's logic (unit), and the secure twin, swarm and PKI as real
# processes over real Fast DDS with real certificates made per suite by scripts/make-pki (label
# security, each executable in a private namespace).
swarmtwin_add_unit_test(writer_partitions_test
  SOURCES writer_partitions_test.cpp
  LIBS swarmtwin::twin_service)

swarmtwin_add_isolated_test(secure_twin_test LABEL security TIMEOUT 600
  SOURCES secure_twin_test.cpp pki.hpp
  LIBS swarmtwin::test_twin_client swarmtwin::test_support swarmtwin::scenario swarmtwin::history)
add_dependencies(secure_twin_test swarmtwin-twin swarmtwin-sim swarmtwin_cli swarmtwin-recorder)

swarmtwin_add_isolated_test(secure_mission_test LABEL security TIMEOUT 600
  SOURCES secure_mission_test.cpp pki.hpp
  LIBS swarmtwin::test_twin_client swarmtwin::test_support swarmtwin::sim_result nlohmann_json::nlohmann_json)
add_dependencies(secure_mission_test swarmtwin-twin swarmtwin-sim)

swarmtwin_add_isolated_test(secure_shards_test LABEL security TIMEOUT 600
  SOURCES secure_shards_test.cpp pki.hpp
  LIBS swarmtwin::test_twin_client swarmtwin::test_support swarmtwin::scenario nlohmann_json::nlohmann_json)
add_dependencies(secure_shards_test swarmtwin-twin swarmtwin-sim swarmtwin_cli swarmtwin-gateway)

if(SWARMTWIN_BUILD_INTEROP)
  swarmtwin_add_isolated_test(cyclone_secure_test LABEL security TIMEOUT 300
    SOURCES cyclone_secure_test.cpp pki.hpp
    LIBS swarmtwin::test_twin_client swarmtwin::test_support)
  target_compile_definitions(cyclone_secure_test PRIVATE
    SWARMTWIN_CYCLONE_CLIENT="$<TARGET_FILE:swarmtwin_cyclone_client>")
  add_dependencies(cyclone_secure_test swarmtwin_cyclone_client swarmtwin-twin)
endif()
