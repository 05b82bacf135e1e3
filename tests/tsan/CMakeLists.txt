# The ThreadSanitizer build's own check (scripts/test-sanitized thread): a race planted in our
# listener code must be reported with tests/tsan.supp in force.
add_executable(planted_race planted_race.cpp)
target_link_libraries(planted_race PRIVATE swarmtwin::dds swarmtwin::warnings)
add_test(NAME tsan_planted_race_test
  COMMAND ${SWARMTWIN_ISOLATED} ${CMAKE_CURRENT_SOURCE_DIR}/tsan_planted_race.sh $<TARGET_FILE:planted_race>
    ${PROJECT_SOURCE_DIR}/tests/tsan.supp)
set_tests_properties(tsan_planted_race_test PROPERTIES LABELS tsan TIMEOUT 180)
