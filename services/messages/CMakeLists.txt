# The domain messages of a mission, as plain structs (no DDS, no JSON): what robots tell each
# other and the twin. services/wire converts them to and from the IDL types.
add_library(swarmtwin_messages INTERFACE)
add_library(swarmtwin::messages ALIAS swarmtwin_messages)
target_link_libraries(swarmtwin_messages INTERFACE swarmtwin::geometry swarmtwin::common)
