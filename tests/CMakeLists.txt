include(GoogleTest)

# Every DDS test runs inside a private network + mount namespace with its own /dev/shm, so it can
# neither send off the host nor meet another test's participants (see tests/isolated.sh).
set(SWARMTWIN_ISOLATED ${CMAKE_CURRENT_SOURCE_DIR}/isolated.sh CACHE INTERNAL "")

# A GoogleTest executable run as one ctest (not one ctest per TEST) reports a GTEST_SKIP as ctest's
# "Skipped" through this pattern, as gtest_discover_tests does for each TEST; scripts/test fails a
# required tier on any skip.
set(SWARMTWIN_GTEST_SKIPPED "\\[  SKIPPED \\]")

# swarmtwin_add_unit_test(NAME SOURCES ... LIBS ...): socket-free GoogleTest, one ctest per TEST.
function(swarmtwin_add_unit_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main swarmtwin::warnings)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit TIMEOUT 60)
endfunction()

# swarmtwin_add_isolated_test(NAME LABEL tier SOURCES ... LIBS ... [TIMEOUT s]): a GoogleTest
# executable that uses DDS; the whole executable runs in one private namespace.
function(swarmtwin_add_isolated_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main swarmtwin::warnings)
  target_compile_definitions(${name} PRIVATE
    SWARMTWIN_BINARY_DIR="${PROJECT_BINARY_DIR}" SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${SWARMTWIN_ISOLATED} $<TARGET_FILE:${name}>)
  set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
    SKIP_REGULAR_EXPRESSION "${SWARMTWIN_GTEST_SKIPPED}")
endfunction()

add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(e2e)
add_subdirectory(gateway)
add_subdirectory(history)
add_subdirectory(security)
add_subdirectory(fem)
add_subdirectory(multihost)
add_subdirectory(fuzz)
if(SWARMTWIN_SANITIZE MATCHES "thread")
  add_subdirectory(tsan)
endif()
if(SWARMTWIN_BUILD_INTEROP)
  add_subdirectory(interop)
endif()
add_subdirectory(bench)  # the load generator the faults need; the benchmarks only if SWARMTWIN_BUILD_BENCHMARKS
add_subdirectory(faults)
