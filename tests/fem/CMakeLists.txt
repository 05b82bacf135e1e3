# The optional "fem" tier: cross-checks against CalculiX (ccx, Debian's calculix-ccx), an
# executable run by the test. Registered only when ccx is on the PATH.
find_program(SWARMTWIN_CCX ccx)
if(SWARMTWIN_CCX)
  add_executable(ccx_shell_cross_check_test ccx_shell_cross_check_test.cpp)
  target_link_libraries(ccx_shell_cross_check_test PRIVATE swarmtwin::world GTest::gtest
    GTest::gtest_main swarmtwin::warnings)
  add_test(NAME ccx_shell_cross_check COMMAND ccx_shell_cross_check_test)
  set_tests_properties(ccx_shell_cross_check PROPERTIES LABELS fem TIMEOUT 900)
else()
  message(STATUS "ccx not found: the fem tier (CalculiX cross-check) is not built")
endif()
