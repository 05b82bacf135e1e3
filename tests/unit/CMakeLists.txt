add_subdirectory(dds)
add_subdirectory(services)
add_subdirectory(twin)
