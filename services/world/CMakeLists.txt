# The physics of the world that the simulator does not guess: the vibration field of failure
# sources from a shell-on-elastic-foundation solver (pure C++ with Eigen, no DDS, no JSON).
add_library(swarmtwin_shell_field
  shell_solver.cpp shell_solver.hpp
  shell_field.cpp shell_field.hpp)
add_library(swarmtwin::shell_field ALIAS swarmtwin_shell_field)
target_include_directories(swarmtwin_shell_field PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmtwin_shell_field
  PUBLIC swarmtwin::field swarmtwin::surface swarmtwin::common Eigen3::Eigen
  PRIVATE swarmtwin::warnings)

# swarmtwin-field: a scenario's sources -> a gridded field file (the scenario loader is defined
# later in the dependency order; an executable may use it).
add_executable(swarmtwin-field field_main.cpp)
target_link_libraries(swarmtwin-field PRIVATE swarmtwin_shell_field swarmtwin_scenario
  CLI11::CLI11 swarmtwin::warnings)
