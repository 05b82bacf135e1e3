# The mission site of a scenario file (surface, obstacles, coverage map, completion, source
# positions): what the twin, the clients and the simulator share. JSON stays private.
add_library(swarmtwin_site site.cpp site.hpp json_reader.hpp)
add_library(swarmtwin::site ALIAS swarmtwin_site)
target_link_libraries(swarmtwin_site
  PUBLIC swarmtwin::geometry swarmtwin::coverage swarmtwin::common
  PRIVATE nlohmann_json::nlohmann_json swarmtwin::warnings)
