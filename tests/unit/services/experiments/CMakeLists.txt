# The experiment runner's statistics, metrics and reports (services/experiments).
swarmtwin_add_unit_test(experiments_test
  SOURCES statistics_test.cpp trial_metrics_test.cpp campaign_test.cpp report_test.cpp
    scenario_generator_test.cpp test_helpers.hpp
  LIBS swarmtwin::experiments)
if(TARGET experiments_test)
  # campaign_test runs the CI-sized scenario from the source tree.
  target_compile_definitions(experiments_test PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The published figures (services/experiments/published.csv, which scripts/experiments compares
# campaigns with) and the tables of EXPERIMENTS.md and EXPERIMENTS-field.md are one: a doc cannot
# drift from the file. The self-test plants a drift and a worse row and checks both are reported.
add_test(NAME published_docs
  COMMAND python3 ${PROJECT_SOURCE_DIR}/services/experiments/published.py check-docs
    ${PROJECT_SOURCE_DIR}/services/experiments/published.csv
    ${PROJECT_SOURCE_DIR}/EXPERIMENTS.md ${PROJECT_SOURCE_DIR}/EXPERIMENTS-field.md)
add_test(NAME published_reports_drift_and_worse_rows
  COMMAND python3 ${PROJECT_SOURCE_DIR}/services/experiments/published.py --self-test)
set_tests_properties(published_docs published_reports_drift_and_worse_rows PROPERTIES LABELS unit)
