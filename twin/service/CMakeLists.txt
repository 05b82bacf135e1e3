add_library(swarmtwin_twin_service
  checkpointer.cpp checkpointer.hpp
  query_answers.cpp query_answers.hpp
  reply_cache.hpp
  status_wire.cpp status_wire.hpp
  twin_service.cpp twin_service.hpp
  writer_partitions.cpp writer_partitions.hpp)
add_library(swarmtwin::twin_service ALIAS swarmtwin_twin_service)
target_link_libraries(swarmtwin_twin_service
  PUBLIC swarmtwin::wire swarmtwin::twin_model swarmtwin::twin_history
  PRIVATE swarmtwin::warnings)

add_executable(swarmtwin-twin main.cpp)
target_link_libraries(swarmtwin-twin PRIVATE swarmtwin::twin_service swarmtwin::site CLI11::CLI11
  swarmtwin::warnings)
