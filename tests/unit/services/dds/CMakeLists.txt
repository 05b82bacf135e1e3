swarmtwin_add_unit_test(dds_qos_test SOURCES qos_test.cpp profile_test.cpp discovery_test.cpp loss_injection_test.cpp reply_filter_test.cpp LIBS swarmtwin::dds)
target_compile_definitions(dds_qos_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
swarmtwin_add_unit_test(participant_slot_test SOURCES participant_slot_test.cpp LIBS swarmtwin::dds)
