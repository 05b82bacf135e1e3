# Hostile-input harnesses (tests/fuzz/README.md). One source per input; each defines
# LLVMFuzzerTestOneInput and is built two ways:
#   SWARMTWIN_FUZZ=ON (clang): fuzz_<name>, a libFuzzer binary (-fsanitize=fuzzer, with the whole
#     build instrumented by address,undefined): scripts/fuzz runs them.
#   otherwise: fuzz_<name>_replay, the same harness with replay_main.cpp, a ctest in the `unit`
#     label that runs every committed seed (corpus/<name>/) and regression input
#     (regressions/<name>/) once; it fails on a broken contract or an empty corpus.
set(_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(SWARMTWIN_FUZZ_HARNESSES)

function(swarmtwin_add_fuzz_harness name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  set(_sources ${_fuzz_dir}/${name}_fuzz.cpp)
  if(SWARMTWIN_FUZZ)
    set(_target fuzz_${name})
    add_executable(${_target} ${_sources})
    target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
  else()
    set(_target fuzz_${name}_replay)
    add_executable(${_target} ${_sources} ${_fuzz_dir}/replay_main.cpp)
    set(_inputs ${_fuzz_dir}/corpus/${name})
    if(EXISTS ${_fuzz_dir}/regressions/${name})
      list(APPEND _inputs ${_fuzz_dir}/regressions/${name})
    endif()
    add_test(NAME fuzz_${name}_corpus_replay COMMAND ${_target} ${_inputs})
    set_tests_properties(fuzz_${name}_corpus_replay PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  target_link_libraries(${_target} PRIVATE ${F_LIBS} swarmtwin::warnings)
  target_compile_definitions(${_target} PRIVATE SWARMTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(SWARMTWIN_FUZZ_HARNESSES ${SWARMTWIN_FUZZ_HARNESSES} ${_target} PARENT_SCOPE)
endfunction()

swarmtwin_add_fuzz_harness(scenario LIBS swarmtwin::scenario nlohmann_json::nlohmann_json)
swarmtwin_add_fuzz_harness(grid_field LIBS swarmtwin::world)
swarmtwin_add_fuzz_harness(ot_import LIBS swarmtwin::twin_model)
swarmtwin_add_fuzz_harness(merge_ot LIBS swarmtwin::coverage)
swarmtwin_add_fuzz_harness(checkpoint LIBS swarmtwin::twin_model)
swarmtwin_add_fuzz_harness(ingest LIBS swarmtwin::twin_model swarmtwin::wire)
swarmtwin_add_fuzz_harness(query LIBS swarmtwin::twin_service)
swarmtwin_add_fuzz_harness(gateway LIBS swarmtwin::gateway_core)
swarmtwin_add_fuzz_harness(mcap LIBS swarmtwin::mcap)

# scripts/fuzz builds this one target.
add_custom_target(fuzz_all DEPENDS ${SWARMTWIN_FUZZ_HARNESSES})

# The generator of the binary seeds (not a test; run it by hand after a format change).
if(NOT SWARMTWIN_FUZZ)
  add_executable(fuzz_make_seeds ${_fuzz_dir}/make_seeds.cpp)
  target_link_libraries(fuzz_make_seeds PRIVATE swarmtwin::twin_model swarmtwin::wire swarmtwin::mcap
    swarmtwin::octomap swarmtwin::warnings)
endif()
