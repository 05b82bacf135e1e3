cmake_minimum_required(VERSION 3.25)
project(swarmtwin VERSION 0.1.0 LANGUAGES C CXX)

# Dependency order. A folder may include only itself and the folders above it; `twin/` and
# `clients/` never include each other. tests/unit/layering.py reads this table and checks every
# #include "..." of every source file against it; the folders marked (no DDS, no JSON) must also
# include neither (the DDS host files of services/sim are named in the test).
#   folder               targets                     what                                    kind
#   idl                  swarmtwin::idl, ::idl_c     generated wire types (build tree only)  (DDS)
#   services/common      swarmtwin::common           errors, ids, formats, control states    (no DDS, no JSON)
#   services/mcap        swarmtwin::mcap             the MCAP file format: writer, reader     (no DDS, no JSON)
#   services/geometry    swarmtwin::geometry         the surface: (u, v) <-> world            (no DDS, no JSON)
#   services/coverage    swarmtwin::coverage         the OctoMap coverage map, .ot format     (no DDS, no JSON)
#   services/messages    swarmtwin::messages         the domain messages robots send          (no DDS, no JSON)
#   services/controller  swarmtwin::controller       the inspection algorithm on a robot      (no DDS, no JSON)
#   services/world       swarmtwin::world            simulated physics: field, body           (no DDS, no JSON)
#   services/scenario    swarmtwin::site             a scenario's mission site                (JSON)
#   services/dds         swarmtwin::dds              participants, QoS, endpoints, queries   (DDS)
#   services/wire        swarmtwin::wire             IDL types <-> domain messages            (DDS)
#   services/history     swarmtwin::history          recordings: checked, channels, mission clock (DDS)
#   services/sim         swarmtwin::simcore, ::scenario, ::sim_dds, ::sim_result, swarmtwin-sim
#                                                    lockstep mission; the swarm over DDS    (core: no DDS, no JSON)
#   services/experiments swarmtwin::experiments      the experiment runner                   (JSON)
#   twin/model           swarmtwin::registry, ::twin_model  ingest, registries, tiles, snapshots (no DDS, no JSON)
#   twin/history         swarmtwin::twin_history     a recording into the model: replay, time travel (DDS)
#   twin/service         swarmtwin::twin_service, swarmtwin-twin  the DDS adapter           (DDS)
#   clients/cli          swarmtwin (CLI)             the operator CLI                         (DDS + JSON)
#   clients/gateway      swarmtwin-gateway           the dashboard's server (HTTP, Foxglove WS) (DDS + JSON)
#   clients/recorder     swarmtwin-recorder          every topic into MCAP, bytes as received (DDS)
#   clients/cyclone      swarmtwin-cyclone           the Cyclone DDS client                   (DDS)
# Only swarmtwin::common puts the source root on the include path (one include root, so headers
# read "services/geometry/surface.hpp"); the link graph follows the table, the test the includes.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SWARMTWIN_BUILD_TESTS "Build the tests" ON)
option(SWARMTWIN_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SWARMTWIN_BUILD_INTEROP "Build the Cyclone DDS interop client and tests" ON)
option(SWARMTWIN_WERROR "Treat warnings as errors (on in CI)" OFF)
# The libFuzzer harnesses of tests/fuzz (scripts/fuzz): clang only; instruments the whole build.
option(SWARMTWIN_FUZZ "Build the libFuzzer harnesses (clang; -fsanitize=fuzzer,address,undefined)" OFF)
if(SWARMTWIN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SWARMTWIN_FUZZ needs clang (CXX=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# A sanitizer build of everything (scripts/test-sanitized): "address,undefined" or "thread".
set(SWARMTWIN_SANITIZE "" CACHE STRING "Sanitizers for the whole build (address,undefined or thread)")
if(SWARMTWIN_SANITIZE)
  add_compile_options(-fsanitize=${SWARMTWIN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SWARMTWIN_SANITIZE})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Warnings come from an INTERFACE target so that generated and third-party code is exempt.
add_library(swarmtwin_warnings INTERFACE)
add_library(swarmtwin::warnings ALIAS swarmtwin_warnings)
# Designated initializers that rely on member defaults are idiomatic C++20: no warning for them.
target_compile_options(swarmtwin_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wno-missing-field-initializers
  $<$<BOOL:${SWARMTWIN_WERROR}>:-Werror>)

# OctoMap's exported config gives variables, not targets: wrap them once.
add_library(swarmtwin_octomap INTERFACE)
add_library(swarmtwin::octomap ALIAS swarmtwin_octomap)
target_include_directories(swarmtwin_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(swarmtwin_octomap INTERFACE ${OCTOMAP_LIBRARIES})

if(SWARMTWIN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(idl)
add_subdirectory(services/common)
add_subdirectory(services/mcap)
add_subdirectory(services/geometry)
add_subdirectory(services/coverage)
add_subdirectory(services/messages)
add_subdirectory(services/controller)
add_subdirectory(services/world)
add_subdirectory(services/scenario)
add_subdirectory(services/dds)
add_subdirectory(services/wire)
add_subdirectory(services/history)
add_subdirectory(services/sim)
add_subdirectory(services/experiments)
add_subdirectory(twin/model)
add_subdirectory(twin/history)
add_subdirectory(twin/service)
add_subdirectory(clients)
add_subdirectory(config)
if(SWARMTWIN_BUILD_TESTS)
  add_subdirectory(tests)
elseif(SWARMTWIN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
