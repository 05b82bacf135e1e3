# Ingest validation and the source / robot registries (no coverage map needed).
add_library(swarmtwin_registry
  ingest.cpp ingest.hpp
  source_registry.cpp source_registry.hpp
  robot_registry.cpp robot_registry.hpp)
add_library(swarmtwin::registry ALIAS swarmtwin_registry)
target_link_libraries(swarmtwin_registry
  PUBLIC swarmtwin::messages swarmtwin::geometry swarmtwin::common
  PRIVATE swarmtwin::warnings)

# The aggregate twin model (coverage map + registries + progress + tiles) and its checkpoints.
add_library(swarmtwin_twin_model
  twin_model.cpp twin_model.hpp
  coverage_tiles.cpp coverage_tiles.hpp
  checkpoint.cpp checkpoint.hpp
  command_tracker.cpp command_tracker.hpp
  mission_events.cpp mission_events.hpp
  operations.cpp operations.hpp)
add_library(swarmtwin::twin_model ALIAS swarmtwin_twin_model)
target_link_libraries(swarmtwin_twin_model
  PUBLIC swarmtwin::registry swarmtwin::coverage
  PRIVATE swarmtwin::warnings)
