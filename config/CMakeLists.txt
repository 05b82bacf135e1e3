# Scenarios and DDS profiles are read from the source tree (SWARMTWIN_CONFIG_DIR); nothing to build.
