#!/bin/sh
# Fresh CLI clients against an idle twin, twin and clients at the same test-transport loss:
# prints how long each STATUS query took and whether it was answered. Run inside a private
# namespace: tests/isolated.sh tests/faults/queries_under_loss.sh BUILD_DIR [LOSS] [TRIES]
build=${1:?build dir}; loss=${2:-30}; tries=${3:-10}
root=$(cd "$(dirname "$0")/../.." && pwd)
export SWARMTWIN_DDS_TEST_LOSS=$loss
"$build/twin/service/swarmtwin-twin" --scenario "$root/config/scenarios/scenario-1.json" >/dev/null 2>&1 &
twin=$!
sleep 1
answered=0
i=1
while [ $i -le "$tries" ]; do
  start=$(date +%s%N)
  if timeout 40 "$build/clients/cli/swarmtwin" status >/dev/null 2>&1; then result=answered; answered=$((answered + 1)); else result="no reply within 5 s"; fi
  echo "| query $i at $loss % loss | $(( ($(date +%s%N) - start) / 1000000 )) ms | $result |"
  i=$((i + 1))
done
echo "| queries at $loss % loss | $answered of $tries answered within the CLI's 5 s |"
kill $twin
wait $twin
