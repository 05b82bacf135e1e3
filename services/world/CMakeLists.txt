# Simulated physics only: the vibration field (the world's ground truth), the inchworm body.
# Nothing of the twin links it.
add_library(swarmtwin_world
  vibration_field.cpp vibration_field.hpp
  inchworm_body.cpp inchworm_body.hpp)
add_library(swarmtwin::world ALIAS swarmtwin_world)
target_link_libraries(swarmtwin_world
  PUBLIC swarmtwin::geometry swarmtwin::controller
  PRIVATE swarmtwin::warnings)
