#!/bin/sh
# The domain code (geometry, map, registries, algorithm, simulation core) knows nothing of DDS or
# JSON. Debian installs those headers in /usr/include where every target sees them, so the link
# graph alone does not enforce this: this test does.
cd "$(dirname "$0")/../.." || exit 2
domain="twin/model services/common services/controller services/world"
# The DDS host of the simulator lives in services/sim too; only its files may include DDS/JSON.
sim_core=$(ls services/sim/*.hpp services/sim/*.cpp | grep -vE '/(dds_|result_json|sim_main)')
found=$(grep -nE '#include *[<"](fastdds|fastrtps|fastcdr|nlohmann|dds/|services/dds/)' \
  $(find $domain -name '*.hpp' -o -name '*.cpp') $sim_core)
if [ -n "$found" ]; then
  echo "domain code includes DDS or JSON headers:"
  echo "$found"
  exit 1
fi
echo "layering: domain code is free of DDS and JSON"
