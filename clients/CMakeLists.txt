add_subdirectory(cli)
if(SWARMTWIN_BUILD_INTEROP)
  add_subdirectory(cyclone)
endif()
