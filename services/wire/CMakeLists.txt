# The one conversions library between the wire types generated from idl/ and the domain messages
# of services/messages: geometry, robot records, swarm messages. Conversions never validate:
# the twin's ingest gate and the robots' controllers check what they receive.
add_library(swarmtwin_wire
  wire_geometry.cpp wire_geometry.hpp
  robot_wire.cpp robot_wire.hpp
  twin_wire.cpp twin_wire.hpp
  shard_status.cpp shard_status.hpp)
add_library(swarmtwin::wire ALIAS swarmtwin_wire)
target_link_libraries(swarmtwin_wire
  PUBLIC swarmtwin::dds swarmtwin::messages swarmtwin::geometry
  PRIVATE swarmtwin::warnings)
