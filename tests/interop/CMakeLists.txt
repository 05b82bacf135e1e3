# Interop tests against a real second DDS vendor (Cyclone DDS 0.10). Each executable runs in a
# private network namespace (swarmtwin_add_isolated_test) and starts swarmtwin-cyclone and, for the
# twin test, the project's executables as child processes.
add_library(swarmtwin_interop_support STATIC
  fastdds_json.cpp fastdds_json.hpp
  interop_paths.cpp interop_paths.hpp)
target_include_directories(swarmtwin_interop_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmtwin_interop_support
  PUBLIC swarmtwin::dds swarmtwin::test_support nlohmann_json::nlohmann_json GTest::gtest
  PRIVATE swarmtwin::warnings)
target_compile_definitions(swarmtwin_interop_support PUBLIC
  SWARMTWIN_CYCLONE_CLIENT="$<TARGET_FILE:swarmtwin_cyclone_client>")
add_dependencies(swarmtwin_interop_support swarmtwin_cyclone_client)

swarmtwin_add_isolated_test(interop_topic_matrix_test LABEL interop
  SOURCES topic_matrix_test.cpp
  LIBS swarmtwin_interop_support
  TIMEOUT 300)

# The twin test starts the lead's executables: swarmtwin-twin (twin/service) and the swarmtwin CLI
# (clients/cli). Where a target is not defined (yet), the test expects the executable at its
# build-tree path and fails naming that path.
if(TARGET swarmtwin-twin)
  set(_twin_executable $<TARGET_FILE:swarmtwin-twin>)
else()
  set(_twin_executable ${PROJECT_BINARY_DIR}/twin/service/swarmtwin-twin)
endif()
set(_cli_executable ${PROJECT_BINARY_DIR}/clients/cli/swarmtwin)
foreach(_cli_target IN ITEMS swarmtwin swarmtwin_cli swarmtwin-cli)
  if(TARGET ${_cli_target})
    set(_cli_executable $<TARGET_FILE:${_cli_target}>)
    set(_cli_dependency ${_cli_target})
    break()
  endif()
endforeach()
swarmtwin_add_isolated_test(interop_twin_ingest_test LABEL interop
  SOURCES twin_ingest_test.cpp
  LIBS swarmtwin_interop_support
  TIMEOUT 300)
target_compile_definitions(interop_twin_ingest_test PRIVATE
  SWARMTWIN_TWIN_EXECUTABLE="${_twin_executable}"
  SWARMTWIN_CLI_EXECUTABLE="${_cli_executable}")
if(TARGET swarmtwin-twin)
  add_dependencies(interop_twin_ingest_test swarmtwin-twin)
endif()
if(_cli_dependency)
  add_dependencies(interop_twin_ingest_test ${_cli_dependency})
endif()
