# The experiment runner's statistics, metrics and reports (services/experiments).
swarmtwin_add_unit_test(experiments_test
  SOURCES statistics_test.cpp trial_metrics_test.cpp campaign_test.cpp report_test.cpp
    scenario_generator_test.cpp test_helpers.hpp
  LIBS swarmtwin::experiments)
if(TARGET experiments_test)
  # campaign_test runs the CI-sized scenario from the source tree.
  target_compile_definitions(experiments_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
