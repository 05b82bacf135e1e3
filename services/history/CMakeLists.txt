# Recordings for reading: checked against this build's IDL, channels resolved to topics and
# writer incarnations, the mission clock. Used by replay (clients/cli) and twin/history.
add_library(swarmtwin_history recording_file.cpp recording_file.hpp recorded.cpp recorded.hpp)
add_library(swarmtwin::history ALIAS swarmtwin_history)
target_link_libraries(swarmtwin_history PUBLIC swarmtwin::dds swarmtwin::mcap PRIVATE swarmtwin::warnings)
