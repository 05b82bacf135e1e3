# Mission history (label integration): recorder, Foxglove's MCAP and OMG IDL readers, replay.
find_program(SWARMTWIN_NODE node)
if(NOT SWARMTWIN_NODE)
  set(SWARMTWIN_NODE node)  # the test then fails, naming the missing program
endif()
add_test(NAME history_recording_test
  COMMAND ${SWARMTWIN_ISOLATED} ${SWARMTWIN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/recording_test.mjs)
set_tests_properties(history_recording_test PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL TRUE
  ENVIRONMENT "SWARMTWIN_SOURCE_DIR=${PROJECT_SOURCE_DIR};SWARMTWIN_BINARY_DIR=${PROJECT_BINARY_DIR}")
# Scenario II: eight robots, three obstacles.
add_test(NAME history_recording_scenario2_test
  COMMAND ${SWARMTWIN_ISOLATED} ${SWARMTWIN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/recording_test.mjs)
set_tests_properties(history_recording_scenario2_test PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL TRUE
  ENVIRONMENT "SWARMTWIN_SOURCE_DIR=${PROJECT_SOURCE_DIR};SWARMTWIN_BINARY_DIR=${PROJECT_BINARY_DIR};HISTORY_SCENARIO=config/scenarios/scenario-2.json;HISTORY_RTF=100")
