#!/usr/bin/env bash
# One twin fed across the multi-host test bed: the twin on host 0, swarmtwin-loadgen playing R robot
# ids on host 1, so every sample crosses the bed's UDP network (no shared memory between hosts).
# Rates: the paper's (one sample per robot per 3 s gait cycle, batches of 1), 10 Hz per robot
# (batches of 1), and unpaced batches of 256 (the ceiling). Latency: probes every 10 ms, write ->
# the twin's count includes it, by the twin's status topic and by query, in ms; the twin's resident
# memory (VmRSS, MiB) at the end of each case. Prints a table.
#
#   tests/multihost/ingest_bench.sh BUILD_DIR [ROBOTS=1000] [DURATION_S=5] [DISCOVERY=simple|ds]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)

if [ "${1:-}" = "--inside" ]; then
  build=$2 robots=$3 duration=$4 discovery=$5 out=$6
  scenario="$repo/config/scenarios/scenario-1.json"
  if [ "$discovery" = ds ]; then
    export SWARMTWIN_DISCOVERY=ds
    (cd "$MULTIHOST_DIR/h0" && exec "$MULTIHOST_ON" 0 fast-discovery-server \
        -x "swarmtwin_ds_server@$MULTIHOST_DIR/h0/fastdds.xml" >"$out/server0.log" 2>&1) &
    (cd "$MULTIHOST_DIR/h1" && exec "$MULTIHOST_ON" 1 fast-discovery-server \
        -x "swarmtwin_ds_backup@$MULTIHOST_DIR/h1/fastdds.xml" >"$out/server1.log" 2>&1) &
    sleep 1
  fi
  json_field() { python3 -c 'import json,sys
lines=[l for l in open(sys.argv[1]) if l.startswith("{")]
d=json.loads(lines[-1]) if lines else {}
for k in sys.argv[2].split("."): d=d.get(k) if isinstance(d,dict) else None
print("-" if d is None else (f"{d:.2f}" if isinstance(d,float) else d))' "$1" "$2"; }
  printf "%-26s %8s %12s %12s %9s %9s %9s %9s %9s %9s\n" case robots "offered S/s" "taken S/s" complete \
    "topic p50" "topic p99" "query p50" "query p99" "twin MiB"
  run() {
    local name=$1 tag=$2; shift 2
    "$MULTIHOST_ON" 0 "$build/twin/service/swarmtwin-twin" --scenario "$scenario" --lease 600 \
      >"$out/$tag-twin.log" 2>&1 &
    local twin=$!
    "$MULTIHOST_ON" 1 "$build/tests/bench/swarmtwin-loadgen" --scenario "$scenario" --robots "$robots" \
      --robot-id-base 1 --wait 60 --duration "$duration" --drain-timeout 20 "$@" >"$out/$tag.log" 2>&1 || true
    local rss
    rss=$(awk '/^VmRSS:/ { printf "%.1f", $2 / 1024 }' "/proc/$twin/status" 2>/dev/null || echo -)
    kill -TERM "$twin" 2>/dev/null || true
    wait "$twin" 2>/dev/null || true
    local log="$out/$tag.log"
    printf "%-26s %8s %12s %12s %9s %9s %9s %9s %9s %9s\n" "$name" "$robots" "$(json_field "$log" offered_rate)" \
      "$(json_field "$log" delivered_rate)" "$(json_field "$log" complete)" \
      "$(json_field "$log" latency_status_topic_ms.p50)" "$(json_field "$log" latency_status_topic_ms.p99)" \
      "$(json_field "$log" latency_query_ms.p50)" "$(json_field "$log" latency_query_ms.p99)" "$rss"
  }
  paper=$(python3 -c "print($robots / 3.0)")
  run "paper (1 S/3 s, batch 1)" paper --rate "$paper" --batch 1 --probe-ms 10 --state-hz 0.33
  run "10 Hz (batch 1)" 10hz --rate $((robots * 10)) --batch 1 --probe-ms 10 --state-hz 1
  run "unpaced (batch 256)" unpaced --rate 0 --batch 256 --state-hz 1
  exit 0
fi

build=$(cd "${1:?usage: ingest_bench.sh BUILD_DIR [ROBOTS] [DURATION_S] [DISCOVERY]}" && pwd)
robots=${2:-1000}
duration=${3:-5}
discovery=${4:-simple}
work=$(mktemp -d /tmp/ingest-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
echo "== one twin (host 0) fed by swarmtwin-loadgen (host 1) over the bed's UDP, $discovery discovery, ${duration} s per case"
"$here/testbed.sh" --hosts 2 -- "$here/ingest_bench.sh" --inside "$build" "$robots" "$duration" "$discovery" "$work"
