# (targets of this folder)
# --- geometry, field, coverage (begin) ---
swarmtwin_add_unit_test(surface_test SOURCES surface_test.cpp LIBS swarmtwin::surface)
swarmtwin_add_unit_test(vibration_field_test SOURCES vibration_field_test.cpp LIBS swarmtwin::field)
# The .ot round-trip test reads the file back with OctoMap's own reader.
swarmtwin_add_unit_test(coverage_map_test SOURCES coverage_map_test.cpp
  LIBS swarmtwin::coverage swarmtwin::octomap)
# --- (end) ---
# --- registries, twin model, checkpoint (begin) ---
swarmtwin_add_unit_test(ingest_test SOURCES ingest_test.cpp LIBS swarmtwin::registry GTest::gmock)
swarmtwin_add_unit_test(source_registry_test SOURCES source_registry_test.cpp
  LIBS swarmtwin::registry GTest::gmock)
swarmtwin_add_unit_test(robot_registry_test SOURCES robot_registry_test.cpp
  LIBS swarmtwin::registry GTest::gmock)
swarmtwin_add_unit_test(twin_model_test SOURCES twin_model_test.cpp LIBS swarmtwin::twin_model GTest::gmock)
swarmtwin_add_unit_test(checkpoint_test SOURCES checkpoint_test.cpp LIBS swarmtwin::twin_model GTest::gmock)
# --- (end) ---
