# A recorded mission fed into the twin model without DDS: offline replay and time travel.
add_library(swarmtwin_twin_history mission_history.cpp mission_history.hpp)
add_library(swarmtwin::twin_history ALIAS swarmtwin_twin_history)
target_link_libraries(swarmtwin_twin_history
  PUBLIC swarmtwin::history swarmtwin::twin_model
  PRIVATE swarmtwin::wire swarmtwin::warnings)
