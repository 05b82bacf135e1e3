# process.hpp: child processes; twin_fixture.hpp (header-only, with the test's path definitions):
# the twin start-up every DDS test against swarmtwin-twin shares.
add_library(swarmtwin_test_support STATIC process.cpp process.hpp twin_fixture.hpp)
add_library(swarmtwin::test_support ALIAS swarmtwin_test_support)
target_include_directories(swarmtwin_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmtwin_test_support PRIVATE swarmtwin::warnings)

# Talks to a running twin over DDS (integration, interop and e2e tests).
add_library(swarmtwin_test_twin_client STATIC twin_client.cpp twin_client.hpp)
add_library(swarmtwin::test_twin_client ALIAS swarmtwin_test_twin_client)
target_link_libraries(swarmtwin_test_twin_client PUBLIC swarmtwin::dds swarmtwin::coverage
  PRIVATE swarmtwin::warnings)
