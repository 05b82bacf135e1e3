add_library(swarmtwin_dds
  check.cpp check.hpp
  endpoint.cpp endpoint.hpp
  participant.cpp participant.hpp
  qos.cpp qos.hpp
  request_reply.cpp request_reply.hpp
  shutdown.cpp shutdown.hpp
  topic_traits.hpp)
add_library(swarmtwin::dds ALIAS swarmtwin_dds)
target_link_libraries(swarmtwin_dds PUBLIC swarmtwin::idl swarmtwin::common Threads::Threads
  PRIVATE swarmtwin::warnings)
target_compile_definitions(swarmtwin_dds PRIVATE SWARMTWIN_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
