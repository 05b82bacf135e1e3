add_subdirectory(model)
add_subdirectory(history)
add_subdirectory(service)
