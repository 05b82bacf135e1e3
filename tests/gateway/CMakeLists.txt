# The dashboard gateway's tests, label `gateway` (scripts/test gateway).
#   gateway_core_test          GatewayCore and SendQueue in process: no sockets, no DDS (promtool lints /metrics)
#   telemetry_api_test         /api/telemetry (Open MCT's history): keys, bounds, messages, the core's route
#   gateway_layering_test      the gateway's core includes no DDS header
#   gateway_alert_rules_test   promtool test rules on config/prometheus/swarmtwin-alerts.yml
#   gateway_*_test (Node)      real processes over real Fast DDS in a private network namespace:
#                              /metrics + REST vs the CLI, the Foxglove protocol with @foxglove/ws-protocol's
#                              client, the page in headless Chromium, pause with and without the token,
#                              events and alarms of a mission with a robot SIGKILLed (operations),
#                              Open MCT with the plugin (clients/openmct) in headless Chromium (openmct),
#                              a sharded twin's shard SIGKILLed and restarted: missing, its event and
#                              alarm, merged again (shards)
add_executable(gateway_core_test gateway_core_test.cpp)
target_link_libraries(gateway_core_test PRIVATE swarmtwin::gateway_core GTest::gtest GTest::gtest_main
  swarmtwin::warnings)
target_compile_definitions(gateway_core_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(gateway_core_test DISCOVERY_MODE PRE_TEST PROPERTIES LABELS gateway TIMEOUT 60)
add_executable(telemetry_api_test telemetry_api_test.cpp)
target_link_libraries(telemetry_api_test PRIVATE swarmtwin::gateway_core GTest::gtest GTest::gtest_main
  swarmtwin::warnings)
gtest_discover_tests(telemetry_api_test DISCOVERY_MODE PRE_TEST PROPERTIES LABELS gateway TIMEOUT 60)

# The alerting rules of config/prometheus on scripted series.
find_program(SWARMTWIN_PROMTOOL promtool)
if(NOT SWARMTWIN_PROMTOOL)
  set(SWARMTWIN_PROMTOOL promtool)  # the test then fails, naming the missing program
endif()
add_test(NAME gateway_alert_rules_test COMMAND ${SWARMTWIN_PROMTOOL} test rules swarmtwin-alerts.test.yml
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/config/prometheus)
set_tests_properties(gateway_alert_rules_test PROPERTIES LABELS gateway TIMEOUT 60)

add_test(NAME gateway_layering_test COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/layering.sh)
set_tests_properties(gateway_layering_test PROPERTIES LABELS gateway TIMEOUT 30)

find_program(SWARMTWIN_NODE node)
if(NOT SWARMTWIN_NODE)
  set(SWARMTWIN_NODE node)  # the tests then fail, naming the missing program
endif()
foreach(test metrics_rest foxglove_protocol page_browser page_pause timeline operations openmct shards)
  add_test(NAME gateway_${test}_test
    COMMAND ${SWARMTWIN_ISOLATED} ${SWARMTWIN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/${test}_test.mjs)
  set_tests_properties(gateway_${test}_test PROPERTIES LABELS gateway TIMEOUT 300 RUN_SERIAL TRUE
    ENVIRONMENT "SWARMTWIN_SOURCE_DIR=${PROJECT_SOURCE_DIR};SWARMTWIN_BINARY_DIR=${PROJECT_BINARY_DIR};GATEWAY_ARTIFACT_DIR=${CMAKE_CURRENT_BINARY_DIR}")
endforeach()
# The page again for Scenario II (three obstacles, eight robots), at 100x real time.
add_test(NAME gateway_page_browser_scenario2_test
  COMMAND ${SWARMTWIN_ISOLATED} ${SWARMTWIN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/page_browser_test.mjs)
set_tests_properties(gateway_page_browser_scenario2_test PROPERTIES LABELS gateway TIMEOUT 300 RUN_SERIAL TRUE
  ENVIRONMENT "SWARMTWIN_SOURCE_DIR=${PROJECT_SOURCE_DIR};SWARMTWIN_BINARY_DIR=${PROJECT_BINARY_DIR};GATEWAY_ARTIFACT_DIR=${CMAKE_CURRENT_BINARY_DIR};GATEWAY_SCENARIO=config/scenarios/scenario-2.json;GATEWAY_RTF=100")
# The page with a twin sharded by region into 2 processes: one mission, merged by the gateway.
add_test(NAME gateway_page_browser_shards_test
  COMMAND ${SWARMTWIN_ISOLATED} ${SWARMTWIN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/page_browser_test.mjs)
set_tests_properties(gateway_page_browser_shards_test PROPERTIES LABELS gateway TIMEOUT 300 RUN_SERIAL TRUE
  ENVIRONMENT "SWARMTWIN_SOURCE_DIR=${PROJECT_SOURCE_DIR};SWARMTWIN_BINARY_DIR=${PROJECT_BINARY_DIR};GATEWAY_ARTIFACT_DIR=${CMAKE_CURRENT_BINARY_DIR};GATEWAY_SHARDS=2")
