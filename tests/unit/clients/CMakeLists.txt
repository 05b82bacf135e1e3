# Unit tests of clients/ (no sockets: nothing here creates a participant).
swarmtwin_add_unit_test(tile_check_test SOURCES cli/tile_check_test.cpp LIBS swarmtwin::cli_core)
swarmtwin_add_unit_test(recording_test SOURCES recorder/recording_test.cpp LIBS swarmtwin::recorder_core)
