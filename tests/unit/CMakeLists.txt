add_subdirectory(dds)
add_subdirectory(services)
add_subdirectory(twin)

add_test(NAME layering COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layering.sh)
set_tests_properties(layering PROPERTIES LABELS unit)
add_subdirectory(experiments)
