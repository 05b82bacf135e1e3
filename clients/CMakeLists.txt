# (targets of this folder)
if(SWARMTWIN_BUILD_INTEROP)
  add_subdirectory(cyclone)
endif()
