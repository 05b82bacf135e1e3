cmake_minimum_required(VERSION 3.25)
project(swarmtwin VERSION 0.1.0 LANGUAGES C CXX)

# Dependency order (a target may depend only on targets above it; checked by the
# `layering` test in tests/unit):
#   services/common      swarmtwin::common       errors, ids, control states          (no DDS, no JSON)
#   twin/model           swarmtwin::surface, ::field, ::coverage, ::registry, ::twin_model
#                                                surface, field, OctoMap map, registries (no DDS, no JSON)
#   services/controller  swarmtwin::controller   the inspection algorithm             (no DDS, no JSON)
#   services/world       swarmtwin::shell_field  shell-on-foundation vibration field  (no DDS, no JSON)
#   services/sim         swarmtwin::simcore      lockstep mission, bodies, transport  (no DDS, no JSON)
#   services/scenario    swarmtwin::scenario     strict JSON scenario loader          (JSON, no DDS)
#   idl                  swarmtwin::idl, ::idl_c generated types (build tree only)    (DDS)
#   services/dds         swarmtwin::dds          participants, QoS, endpoints, queries (DDS)
#   services/sim         swarmtwin::sim_dds      the swarm over DDS, swarmtwin-sim    (DDS + JSON)
#   twin/service         swarmtwin::twin_service swarmtwin-twin                       (DDS)
#   services/experiments swarmtwin-campaign      the experiment runner                (JSON)
#   clients              swarmtwin (CLI), swarmtwin-cyclone                          (DDS + JSON)
# tests/unit/layering.sh checks that the domain code includes no DDS or JSON header.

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

add_subdirectory(services/common)
add_subdirectory(twin/model)
add_subdirectory(services/controller)
add_subdirectory(services/world)
add_subdirectory(services/scenario)
add_subdirectory(services/sim)
add_subdirectory(idl)
add_subdirectory(services/dds)
add_subdirectory(twin/service)
add_subdirectory(clients)
add_subdirectory(services/experiments)
add_subdirectory(config)
if(SWARMTWIN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
