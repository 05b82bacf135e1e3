# The inspection algorithm (paper Algorithm 1): pure C++, no DDS, no JSON.
add_library(swarmtwin_controller
  controller.cpp controller.hpp
  cue.hpp
  declaration_policy.cpp declaration_policy.hpp
  directed_walk.cpp directed_walk.hpp
  levy_walk.cpp levy_walk.hpp
  motion.cpp motion.hpp
  parameters.cpp parameters.hpp
  paper_walk.cpp paper_walk.hpp
  path_planner.cpp path_planner.hpp
  peak_bracket.cpp peak_bracket.hpp
  potential_field.cpp potential_field.hpp
  pso.cpp pso.hpp
  strategy.hpp
  sweep.cpp sweep.hpp
  sweep_walk.cpp sweep_walk.hpp
  walk_behaviour.hpp
  declared_field.cpp declared_field.hpp
  sweep_plan.cpp sweep_plan.hpp)
add_library(swarmtwin::controller ALIAS swarmtwin_controller)
target_link_libraries(swarmtwin_controller
  PUBLIC swarmtwin::common swarmtwin::geometry swarmtwin::coverage swarmtwin::messages Eigen3::Eigen
  PRIVATE swarmtwin::warnings)
