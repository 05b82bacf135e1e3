# Interop tests against a real second DDS vendor (Cyclone DDS 0.10). Each executable runs in a
# private network namespace (swarmtwin_add_isolated_test) and starts swarmtwin-cyclone and, for the
# twin test, the project's executables as child processes.
add_library(swarmtwin_interop_support STATIC
  child_process.cpp child_process.hpp
  fastdds_json.cpp fastdds_json.hpp
  interop_paths.cpp interop_paths.hpp)
target_include_directories(swarmtwin_interop_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmtwin_interop_support
  PUBLIC swarmtwin::dds nlohmann_json::nlohmann_json GTest::gtest
  PRIVATE swarmtwin::warnings)
target_compile_definitions(swarmtwin_interop_support PUBLIC
  SWARMTWIN_CYCLONE_CLIENT="$<TARGET_FILE:swarmtwin_cyclone_client>")
add_dependencies(swarmtwin_interop_support swarmtwin_cyclone_client)

swarmtwin_add_isolated_test(interop_topic_matrix_test LABEL interop
  SOURCES topic_matrix_test.cpp
  LIBS swarmtwin_interop_support
  TIMEOUT 300)
