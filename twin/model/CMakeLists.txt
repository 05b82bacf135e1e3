# (targets of this folder)
# --- geometry, field, coverage (begin) ---
add_library(swarmtwin_surface surface.cpp surface.hpp)
add_library(swarmtwin::surface ALIAS swarmtwin_surface)
target_link_libraries(swarmtwin_surface
  PUBLIC Eigen3::Eigen swarmtwin::common
  PRIVATE swarmtwin::warnings)

add_library(swarmtwin_field vibration_field.cpp vibration_field.hpp)
add_library(swarmtwin::field ALIAS swarmtwin_field)
target_link_libraries(swarmtwin_field PUBLIC swarmtwin::surface PRIVATE swarmtwin::warnings)

# OctoMap stays private: no octomap type appears in coverage_map.hpp.
add_library(swarmtwin_coverage coverage_map.cpp coverage_map.hpp)
add_library(swarmtwin::coverage ALIAS swarmtwin_coverage)
target_link_libraries(swarmtwin_coverage
  PUBLIC swarmtwin::surface
  PRIVATE swarmtwin::octomap swarmtwin::warnings)
# --- (end) ---
# --- registries, twin model, checkpoint (begin) ---
# Ingest validation and the source / robot registries (no coverage map needed).
add_library(swarmtwin_registry
  ingest.cpp ingest.hpp records.hpp format.hpp
  source_registry.cpp source_registry.hpp
  robot_registry.cpp robot_registry.hpp)
add_library(swarmtwin::registry ALIAS swarmtwin_registry)
target_link_libraries(swarmtwin_registry
  PUBLIC swarmtwin::surface swarmtwin::common
  PRIVATE swarmtwin::warnings)

# The aggregate twin model (coverage map + registries + progress + tiles) and its checkpoints.
add_library(swarmtwin_twin_model
  twin_model.cpp twin_model.hpp
  coverage_tiles.cpp coverage_tiles.hpp
  checkpoint.cpp checkpoint.hpp)
add_library(swarmtwin::twin_model ALIAS swarmtwin_twin_model)
target_link_libraries(swarmtwin_twin_model
  PUBLIC swarmtwin::registry swarmtwin::coverage
  PRIVATE swarmtwin::warnings)
# --- (end) ---
