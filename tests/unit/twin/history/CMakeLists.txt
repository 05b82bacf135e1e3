swarmtwin_add_unit_test(mission_history_test SOURCES mission_history_test.cpp
  LIBS swarmtwin::twin_history swarmtwin::wire)
