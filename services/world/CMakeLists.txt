# Simulated physics only: the vibration fields (the world's ground truth: Gaussian, gridded, and
# the shell-on-elastic-foundation solver), the inchworm body. Nothing of the twin links it.
add_library(swarmtwin_world
  vibration_field.cpp vibration_field.hpp
  inchworm_body.cpp inchworm_body.hpp
  shell_solver.cpp shell_solver.hpp
  shell_field.cpp shell_field.hpp)
add_library(swarmtwin::world ALIAS swarmtwin_world)
target_link_libraries(swarmtwin_world
  PUBLIC swarmtwin::geometry swarmtwin::controller Eigen3::Eigen
  PRIVATE swarmtwin::warnings)
