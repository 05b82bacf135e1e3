# The multi-host tier: the test bed (testbed.sh), the discovery benchmark's probe, and the
# multihost ctest label (a twin, a simulated swarm and the CLI on three hosts of the bed).

# One process of the discovery benchmark (discovery_bench.sh): P participants, bounded waits.
add_executable(swarmtwin_discovery_probe discovery_probe.cpp)
set_target_properties(swarmtwin_discovery_probe PROPERTIES OUTPUT_NAME swarmtwin-discovery-probe)
target_link_libraries(swarmtwin_discovery_probe PRIVATE swarmtwin::dds CLI11::CLI11 swarmtwin::warnings)
