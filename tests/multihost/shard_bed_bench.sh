#!/usr/bin/env bash
# The twin sharded by region across the multi-host test bed: for M = 1, 2, 4 shards, shard K on
# host K, and one swarmtwin-loadgen on every one of the H hosts (10 by default), each playing R
# robot ids (seeded by its host, so every M gets the same samples), all started together. Every
# sample crosses the bed's UDP to every shard (private /dev/shm per host). Per M:
#   build s      wall time from the shards' start to all of them "waiting for robots" (the
#                ceiling run's)
#   match s      the slowest load generator's discovery: its participant created -> its writer
#                matched all M shards' readers
#   10Hz b1      H x 100 robots (1000 robots), one sample per robot every 100 ms for 10 s, one
#                message per sample: "S/s" = samples counted by every shard / time from the first
#                write until the slowest shard counted the last one; "all": every sample counted
#   10Hz b10     the same in batches of 10 (a robot sends its last second's samples at once), to
#                1000 more robot ids on the same shards
#   ceiling      H x 1000 robot ids (10 000 of the twin's 16 384), 1024 samples each, unpaced
#                batches of 256, on fresh shards
#   shard MiB    VmRSS of each shard at the end (mean [max]); loadgen MiB the same for the
#                load generators (the ceiling run's)
#   export       `swarmtwin map export` of the merged map: seconds, and whether the .ot file is
#                byte for byte the single twin's (M = 1) of the same samples ("=" or "differs")
# Then, per M, the latency from a write to the merged view (every shard counted it), by the status
# topic and by query, from one load generator alone on the last host: 1000 robots at 10 Hz
# (10 000 S/s, batches of 1), probes every 10 ms, 5 s. Prints two tables; never fails on a number.
# The machine's 2 cores carry all hosts: what it shows is the cost of the shards and the network
# between them, not what M machines would give.
#
#   tests/multihost/shard_bed_bench.sh BUILD_DIR [HOSTS=10] [SIDE_M=100] [SHARDS=1 2 4]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)

if [ "${1:-}" = --inside ]; then
  build=$2 work=$3 side=$4
  shift 4
  shards=("$@")
  hosts=$MULTIHOST_HOSTS
  twin="$build/twin/service/swarmtwin-twin"
  loadgen="$build/tests/bench/swarmtwin-loadgen"
  cli="$build/clients/cli/swarmtwin"
  last=$((hosts - 1))
  scenario="$work/patch.json"
  # shellcheck source=tests/multihost/bench_common.sh
  . "$here/bench_common.sh"
  patch_scenario "$repo" "$side" "$scenario"
  # One load per host, all at once; prints "taken_rate complete slowest_match_s loadgen_MiB".
  load() {
    local tag=$1 m=$2 robots=$3 base=$4 total=$5
    shift 5
    local pids=() h
    for ((h = 0; h < hosts; h++)); do
      # Host 0's generator times the end (a STATUS query every 50 ms); the others only wait for
      # it, once a second: every query goes to every shard, and every reply to every client.
      local monitor=1000
      [ "$h" -eq 0 ] && monitor=50
      "$MULTIHOST_ON" "$h" "$loadgen" --scenario "$scenario" --robots "$robots" --robot-id-base $((base + h * robots)) \
        --seed $((h + 1)) --readers "$m" --expect-total "$total" --monitor-ms "$monitor" --wait 120 \
        --drain-timeout 120 --state-hz 1 "$@" \
        >"$work/$tag-h$h.log" 2>"$work/$tag-h$h.err" &
      pids+=($!)
    done
    sleep 3
    local mib
    mib=$(rss_of "${pids[@]}")
    wait "${pids[@]}" || true
    python3 - "$mib" $(for ((h = 0; h < hosts; h++)); do echo "$work/$tag-h$h.log"; done) <<'EOF'
import json, sys
runs = []
for path in sys.argv[2:]:
    lines = [l for l in open(path) if l.startswith("{")]
    if lines: runs.append(json.loads(lines[-1]))
if not runs:
    print("- no - -"); sys.exit()
# Every generator's count is the twin's (the slowest shard's) total, earlier phases' samples
# included; host 0's times the end of this phase's samples.
first = runs[0]
sent = sum(d["sent_samples"] for d in runs)
rate = sent / first["delivered_s"] if first["delivered_s"] > 0 else 0
print("%.0f %s %.2f %s" % (rate, "all" if all(d["complete"] for d in runs) and len(runs) == len(sys.argv) - 2 else "NO",
                           max(d["match_s"] for d in runs), sys.argv[1].replace(" ", "")))
EOF
  }

  pids=()
  start_shards() {  # M TAG: M fresh shards, one per host; sets pids and build_s
    local m=$1 tag=$2 k
    pids=()
    local t0
    t0=$(date +%s.%N)
    for ((k = 0; k < m; k++)); do
      "$MULTIHOST_ON" "$k" "$twin" --scenario "$scenario" --shard "$k/$m" --lease 600 >"$work/$tag-shard$k.log" 2>&1 &
      pids+=($!)
    done
    for ((k = 0; k < m; k++)); do
      until grep -qs "waiting for robots" "$work/$tag-shard$k.log"; do
        kill -0 "${pids[$k]}" 2>/dev/null || { cat "$work/$tag-shard$k.log" >&2; exit 1; }
        sleep 0.1
      done
    done
    build_s=$(python3 -c "import time; print(f'{time.time() - $t0:.1f}')")
  }
  stop_shards() {
    kill -TERM "${pids[@]}" 2>/dev/null || true
    wait "${pids[@]}" 2>/dev/null || true
  }

  printf "%-6s %7s %7s %11s %4s %11s %4s %12s %4s %12s %12s %8s %6s\n" shards "build s" "match s" "10Hz b1 S/s" all \
    "10Hz b10" all "ceiling S/s" all "shard MiB" "loadgen MiB" "export s" "= M=1"
  latency=()
  for m in "${shards[@]}"; do
    # 10 Hz: H x 100 robots, 100 samples each; then the latency probe on the same shards.
    start_shards "$m" "m$m-10hz"
    read -r hz_rate hz_all match_s _ < <(load "m$m-10hz" "$m" 100 1 $((hosts * 100 * 100)) \
      --rate 1000 --batch 1 --samples-per-robot 100)
    read -r hz10_rate hz10_all _ _ < <(load "m$m-10hz-b10" "$m" 100 10001 $((2 * hosts * 100 * 100)) \
      --rate 1000 --batch 10 --samples-per-robot 100)
    "$MULTIHOST_ON" "$last" "$loadgen" --scenario "$scenario" --robots 1000 --robot-id-base 20001 --readers "$m" \
      --rate 10000 --batch 1 --duration 5 --probe-ms 10 --state-hz 1 --wait 60 --drain-timeout 20 \
      >"$work/m$m-latency.log" 2>&1 || true
    latency+=("$(latency_row "$work/m$m-latency.log" "$m" 6)")
    stop_shards
    # The ceiling: fresh shards, H x 1000 robot ids, 1024 samples each, unpaced.
    start_shards "$m" "m$m-ceiling"
    read -r ceil_rate ceil_all match2_s lg_mib < <(load "m$m-ceiling" "$m" 1000 1 $((hosts * 1000 * 1024)) \
      --rate 0 --batch 256 --samples-per-robot 1024)
    match_s=$(python3 -c "print(max($match_s, $match2_s))")
    shard_mib=$(rss_of "${pids[@]}")
    t0=$(date +%s%N)
    "$MULTIHOST_ON" "$last" "$cli" map export "$work/m$m.ot" --timeout 120 >/dev/null 2>"$work/m$m-export.err" || true
    export_s=$(python3 -c "print(f'{($(date +%s%N) - $t0) / 1e9:.2f}')")
    same=-
    if [ -s "$work/m$m.ot" ] && [ -s "$work/m${shards[0]}.ot" ]; then
      if cmp -s "$work/m$m.ot" "$work/m${shards[0]}.ot"; then same="="; else same=differs; fi
    fi
    printf "%-6s %7s %7s %11s %4s %11s %4s %12s %4s %12s %12s %8s %6s\n" "$m" "$build_s" "$match_s" "$hz_rate" \
      "$hz_all" "$hz10_rate" "$hz10_all" "$ceil_rate" "$ceil_all" "$shard_mib" "$lg_mib" "$export_s" "$same"
    stop_shards
  done
  echo "== write -> every shard counted it (one load generator on host $last: 1000 robots at 10 Hz), ms"
  printf "%-6s %12s %12s %12s %12s\n" shards "topic p50" "topic p99" "query p50" "query p99"
  printf '%s\n' "${latency[@]}"
  exit 0
fi

build=$(cd "${1:?usage: shard_bed_bench.sh BUILD_DIR [HOSTS] [SIDE_M] [SHARDS...]}" && pwd)
hosts=${2:-10}
side=${3:-100}
shift 3 || shift $#
shards=("$@")
[ ${#shards[@]} -eq 0 ] && shards=(1 2 4)
work=$(mktemp -d /tmp/shard-bed-bench.XXXXXX)
trap '[ -n "${SWARMTWIN_KEEP_WORK:-}" ] || rm -rf "$work"' EXIT
echo "== twin sharded by region on hosts 0..M-1 of a $hosts-host bed, one load generator per host, ${side} m x ${side} m patch"
"$here/testbed.sh" --hosts "$hosts" -- "$0" --inside "$build" "$work" "$side" "${shards[@]}"
