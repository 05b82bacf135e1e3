# Socket-free unit tests; the folders mirror the source folders.
add_subdirectory(services)
add_subdirectory(twin)
add_subdirectory(clients)

# The include graph against the dependency order of the root CMakeLists.txt, and a self-test
# that the check reports a planted violation of each of its rules.
add_test(NAME layering COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME layering_reports_violations COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering.py --self-test)
# scripts/test's judge of a tier's run: it must see a skip of each kind and a tier without tests.
add_test(NAME ctest_report_fails_skips_and_empty_tiers
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/ctest_report.py --self-test)
# Every source folder has a README, and the files READMEs name exist.
add_test(NAME folder_readmes COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/folder_readmes.py ${PROJECT_SOURCE_DIR})
add_test(NAME folder_readmes_reports_problems COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/folder_readmes.py --self-test)
set_tests_properties(layering layering_reports_violations ctest_report_fails_skips_and_empty_tiers
  folder_readmes folder_readmes_reports_problems PROPERTIES LABELS unit)
