swarmtwin_add_unit_test(ingest_test SOURCES ingest_test.cpp LIBS swarmtwin::registry GTest::gmock)
swarmtwin_add_unit_test(source_registry_test SOURCES source_registry_test.cpp
  LIBS swarmtwin::registry GTest::gmock)
swarmtwin_add_unit_test(robot_registry_test SOURCES robot_registry_test.cpp
  LIBS swarmtwin::registry GTest::gmock)
swarmtwin_add_unit_test(twin_model_test SOURCES twin_model_test.cpp LIBS swarmtwin::twin_model GTest::gmock)
swarmtwin_add_unit_test(checkpoint_test SOURCES checkpoint_test.cpp LIBS swarmtwin::twin_model GTest::gmock)
target_compile_definitions(checkpoint_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
swarmtwin_add_unit_test(operations_test SOURCES operations_test.cpp LIBS swarmtwin::twin_model GTest::gmock)
swarmtwin_add_unit_test(command_tracker_test SOURCES command_tracker_test.cpp LIBS swarmtwin::twin_model GTest::gmock)
