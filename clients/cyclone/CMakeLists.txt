# swarmtwin-cyclone: the Cyclone DDS C client, generated from the same IDL (swarmtwin::idl_c).
add_executable(swarmtwin_cyclone_client
  main.c
  args.c args.h
  check.c check.h
  cmd_monitor.c
  cmd_robot.c
  cmd_status.c
  cmd_topic.c
  commands.h
  common_flags.c
  json.c json.h
  topics.c topics.h
  wire_fill.c wire_fill.h
  wire_json.c wire_json.h)
set_target_properties(swarmtwin_cyclone_client PROPERTIES
  OUTPUT_NAME swarmtwin-cyclone
  C_STANDARD 11
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_include_directories(swarmtwin_cyclone_client PRIVATE ${PROJECT_SOURCE_DIR})
# setenv, access, getpid are POSIX.
target_compile_definitions(swarmtwin_cyclone_client PRIVATE
  _POSIX_C_SOURCE=200809L
  SWARMTWIN_CYCLONE_PROFILE="${PROJECT_SOURCE_DIR}/config/dds/cyclonedds-loopback.xml")
target_link_libraries(swarmtwin_cyclone_client PRIVATE swarmtwin::idl_c m swarmtwin::warnings)
add_executable(swarmtwin::cyclone_client ALIAS swarmtwin_cyclone_client)
