# The DDS-free parts of the twin service (no sockets: nothing here creates a participant).
swarmtwin_add_unit_test(reply_cache_test SOURCES reply_cache_test.cpp LIBS swarmtwin::twin_service)
swarmtwin_add_unit_test(checkpointer_test SOURCES checkpointer_test.cpp LIBS swarmtwin::twin_service)

add_test(NAME twin_links_no_robot_code
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/twin_links_no_robot_code.sh $<TARGET_FILE:swarmtwin-twin>)
set_tests_properties(twin_links_no_robot_code PROPERTIES LABELS unit)
