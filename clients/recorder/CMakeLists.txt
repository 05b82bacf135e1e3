# swarmtwin-recorder: every topic of a mission into MCAP (services/mcap), bytes as received.
add_library(swarmtwin_recorder_core STATIC recording.cpp recording.hpp)
add_library(swarmtwin::recorder_core ALIAS swarmtwin_recorder_core)
target_link_libraries(swarmtwin_recorder_core PUBLIC swarmtwin::common swarmtwin::mcap PRIVATE swarmtwin::warnings)

add_executable(swarmtwin-recorder main.cpp)
target_link_libraries(swarmtwin-recorder PRIVATE swarmtwin::recorder_core swarmtwin::dds CLI11::CLI11
  swarmtwin::warnings)
target_compile_definitions(swarmtwin-recorder PRIVATE SWARMTWIN_VERSION="${PROJECT_VERSION}")
