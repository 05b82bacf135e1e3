# swarmtwin-gateway: the dashboard's server. swarmtwin_gateway_core is DDS-free (HTTP and the
# Foxglove WebSocket protocol as data, the send queues, /metrics); the DDS adapter and civetweb
# glue are thin layers in the executable's library.
find_package(civetweb REQUIRED)
find_package(prometheus-cpp REQUIRED)

add_library(swarmtwin_gateway_core STATIC
  channels.cpp channels.hpp
  foxglove_scene.cpp foxglove_scene.hpp
  gateway_core.cpp gateway_core.hpp
  operations_view.cpp operations_view.hpp
  send_queue.cpp send_queue.hpp
  telemetry_api.cpp telemetry_api.hpp)
add_library(swarmtwin::gateway_core ALIAS swarmtwin_gateway_core)
target_link_libraries(swarmtwin_gateway_core
  PUBLIC swarmtwin::common nlohmann_json::nlohmann_json prometheus-cpp::core
  PRIVATE swarmtwin::warnings)

add_library(swarmtwin_gateway STATIC
  dds_adapter.cpp dds_adapter.hpp
  playback.cpp playback.hpp
  recording_index.cpp recording_index.hpp
  scene.cpp scene.hpp
  shard_view.cpp shard_view.hpp
  web_server.cpp web_server.hpp)
add_library(swarmtwin::gateway ALIAS swarmtwin_gateway)
target_link_libraries(swarmtwin_gateway
  PUBLIC swarmtwin::gateway_core swarmtwin::cli_core swarmtwin::history swarmtwin::site civetweb::civetweb
  PRIVATE swarmtwin::warnings)

add_executable(swarmtwin-gateway main.cpp)
target_link_libraries(swarmtwin-gateway PRIVATE swarmtwin::gateway CLI11::CLI11 swarmtwin::warnings)
target_compile_definitions(swarmtwin-gateway PRIVATE
  SWARMTWIN_DASHBOARD_DIR="${PROJECT_SOURCE_DIR}/clients/dashboard"
  SWARMTWIN_OPENMCT_DIR="${PROJECT_SOURCE_DIR}/clients/openmct")
