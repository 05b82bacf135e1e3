#!/usr/bin/env bash
# The twin sharded by region (swarmtwin-twin --shard K/M) against one twin, in the same run, on a
# patch of SIDE x SIDE metres (10 cm cells): for M = 1, 2, 4 shards on this host, in a private
# network namespace (tests/isolated.sh), fed by swarmtwin-loadgen playing 1000 robots with a fixed
# number of samples each (so every M gets the same samples):
#   build s     wall time from start to "waiting for robots" (the map built), slowest shard
#   idle MiB    VmRSS of each shard with its map built, before any sample (mean; max in brackets)
#   MiB/shard   VmRSS of each shard after the load (mean; max in brackets)
#   taken S/s   samples per second until every shard had counted every sample (unpaced, batches of 256)
#   status ms   round trip of a STATUS query to every shard (QueryClient::RequestAllShards, the
#               load generator's persistent client, every 20 ms during the load): p50 / p99
#   export s    `swarmtwin map export` (every shard's .ot, merged), one run
#   cells       covered cells of the merged view, which must equal the single twin's
# Then, per M, the latency from a write to the merged view (every shard counted the sample), by
# the status topic and by query, probes every 10 ms, at 10 Hz per robot (10 000 S/s, batches of
# 1, 5 s). Prints two tables. The host has 2 cores: M shards and the load generator share them, so the taken
# rate shows what sharding costs on one host, not what M hosts would give.
#
#   tests/multihost/shard_bench.sh BUILD_DIR [SIDE_M=100] [SAMPLES_PER_ROBOT=2048] [SHARDS=1 2 4]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)

if [ "${1:-}" != --inside ]; then
  build=$(cd "${1:?usage: shard_bench.sh BUILD_DIR [SIDE_M] [SAMPLES_PER_ROBOT] [SHARDS...]}" && pwd)
  shift
  work=$(mktemp -d /tmp/shard-bench.XXXXXX)
  trap 'rm -rf "$work"' EXIT
  "$repo/tests/isolated.sh" "$0" --inside "$build" "$work" "$@"
  exit $?
fi
build=$2 work=$3 side=${4:-100} per_robot=${5:-2048}
shift 5 || shift $#
shards=("$@")
[ ${#shards[@]} -eq 0 ] && shards=(1 2 4)
latency=()
cli="$build/clients/cli/swarmtwin"
scenario="$work/patch.json"
# shellcheck source=tests/multihost/bench_common.sh
. "$here/bench_common.sh"
patch_scenario "$repo" "$side" "$scenario"

echo "== ${side} m x ${side} m patch, 1000 robots x $per_robot samples (batches of 256), this host"
printf "%-7s %8s %16s %16s %12s %10s %9s %10s\n" shards "build s" "idle MiB" "MiB/shard" "taken S/s" "status ms" \
  "export s" cells
for m in "${shards[@]}"; do
  pids=()
  start=$(date +%s.%N)
  for ((k = 0; k < m; k++)); do
    "$build/twin/service/swarmtwin-twin" --scenario "$scenario" --shard "$k/$m" --lease 600 \
      >"$work/m$m-shard$k.log" 2>&1 &
    pids+=($!)
  done
  for ((k = 0; k < m; k++)); do
    until grep -qs "waiting for robots" "$work/m$m-shard$k.log"; do
      kill -0 "${pids[$k]}" 2>/dev/null || { cat "$work/m$m-shard$k.log"; exit 1; }
      sleep 0.1
    done
  done
  build_s=$(python3 -c "import time; print(f'{time.time() - $start:.1f}')")
  idle=$(rss_of "${pids[@]}")
  "$build/tests/bench/swarmtwin-loadgen" --scenario "$scenario" --robots 1000 --rate 0 --batch 256 \
    --samples-per-robot "$per_robot" --wait 60 --drain-timeout 120 --state-hz 1 >"$work/m$m-load.log" 2>&1 || true
  read -r taken status_ms < <(python3 -c 'import json,sys
lines=[l for l in open(sys.argv[1]) if l.startswith("{")]
d=json.loads(lines[-1]) if lines else {}
rate = ("%.0f" % d["delivered_rate"] + ("" if d["complete"] else "(incomplete)")) if d else "-"
rtt = d.get("query_rtt_ms", {})
print(rate, "%.1f/%.1f" % (rtt["p50"], rtt["p99"]) if rtt else "-")' "$work/m$m-load.log")
  rss=$(rss_of "${pids[@]}")
  "$cli" status --json --timeout 20 >"$work/m$m-status.json"
  t0=$(date +%s%N)
  "$cli" map export "$work/m$m.ot" --timeout 120 >/dev/null
  export_s=$(python3 -c "print(f'{($(date +%s%N) - $t0) / 1e9:.2f}')")
  cells=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["covered_cells"])' "$work/m$m-status.json")
  printf "%-7s %8s %16s %16s %12s %10s %9s %10s\n" "$m" "$build_s" "$idle" "$rss" "$taken" "$status_ms" "$export_s" \
    "$cells"
  "$build/tests/bench/swarmtwin-loadgen" --scenario "$scenario" --robots 1000 --robot-id-base 2001 --rate 10000 \
    --batch 1 --duration 5 --probe-ms 10 --state-hz 1 --wait 60 --drain-timeout 20 >"$work/m$m-latency.log" 2>&1 || true
  latency+=("$(latency_row "$work/m$m-latency.log" "$m" 7)")
  kill -TERM "${pids[@]}" 2>/dev/null || true
  wait "${pids[@]}" 2>/dev/null || true
done
echo "== write -> every shard counted it, 10 Hz per robot (10 000 S/s), ms"
printf "%-7s %12s %12s %12s %12s\n" shards "topic p50" "topic p99" "query p50" "query p99"
printf '%s\n' "${latency[@]}"
