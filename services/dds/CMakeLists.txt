# OpenSSL: security.cpp checks the DDS Security files itself, to name the file that is wrong.
find_package(OpenSSL REQUIRED)
add_library(swarmtwin_dds
  check.cpp check.hpp
  discovery.cpp discovery.hpp
  endpoint.cpp endpoint.hpp
  middleware_log.cpp middleware_log.hpp
  loss_injection.cpp loss_injection.hpp
  participant.cpp participant.hpp participant_slot.cpp participant_slot.hpp
  partitions.cpp partitions.hpp
  qos.cpp qos.hpp
  raw_endpoint.cpp raw_endpoint.hpp
  reply_filter.cpp reply_filter.hpp
  request_reply.cpp request_reply.hpp
  security.cpp security.hpp
  shutdown.cpp shutdown.hpp
  topic_traits.hpp
  writer_directory.cpp writer_directory.hpp)
add_library(swarmtwin::dds ALIAS swarmtwin_dds)
target_link_libraries(swarmtwin_dds PUBLIC swarmtwin::idl swarmtwin::common Threads::Threads
  PRIVATE swarmtwin::warnings OpenSSL::Crypto)
target_compile_definitions(swarmtwin_dds PRIVATE SWARMTWIN_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
