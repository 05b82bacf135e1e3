# Google Benchmark programs: they print tables and never pass or fail on timing.
find_package(benchmark REQUIRED)

# --- geometry, field, coverage (begin) ---
add_executable(swarmtwin_bench_coverage coverage_stamp_bench.cpp)
target_link_libraries(swarmtwin_bench_coverage PRIVATE
  swarmtwin::coverage benchmark::benchmark benchmark::benchmark_main swarmtwin::warnings)
target_compile_features(swarmtwin_bench_coverage PRIVATE cxx_std_20)
# --- (end) ---
