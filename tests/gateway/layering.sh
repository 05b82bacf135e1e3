#!/bin/sh
# The gateway's core (HTTP, the Foxglove protocol, send queues, /metrics) is DDS-free: only the DDS
# adapter, the scene builder, the civetweb glue and main may include DDS or CLI headers.
cd "$(dirname "$0")/../.." || exit 2
core="clients/gateway/gateway_core.hpp clients/gateway/gateway_core.cpp clients/gateway/channels.hpp
      clients/gateway/channels.cpp clients/gateway/send_queue.hpp clients/gateway/send_queue.cpp
      clients/gateway/foxglove_scene.hpp clients/gateway/foxglove_scene.cpp
      clients/gateway/telemetry_api.hpp clients/gateway/telemetry_api.cpp"
found=$(grep -nE '#include *[<"](fastdds|fastrtps|fastcdr|dds/|services/dds/|clients/cli/|civetweb)' $core)
if [ -n "$found" ]; then
  echo "the gateway core includes DDS, CLI or civetweb headers:"
  echo "$found"
  exit 1
fi
echo "layering: the gateway core is free of DDS"
