# The curved surface: (u, v) <-> world embedding, obstacles, geodesic helpers (no DDS, no JSON).
add_library(swarmtwin_geometry surface.cpp surface.hpp)
add_library(swarmtwin::geometry ALIAS swarmtwin_geometry)
target_link_libraries(swarmtwin_geometry
  PUBLIC Eigen3::Eigen swarmtwin::common
  PRIVATE swarmtwin::warnings)
