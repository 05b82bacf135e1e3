#!/usr/bin/env bash
# The cost of DDS Security, measured in one run on the same load: the twin unsecured, with
# governance "sign" (AES-GMAC) and with "encrypt" (AES-GCM, the default); and the discovery time of
# secure and unsecured robot participants. Prints tables; never fails on a number.
#
#   tests/bench/security_bench.sh BUILD_DIR [DURATION_S=4] [REPS=3] [SECTIONS=ingest,latency,discovery]
#
# Run it inside a private namespace: tests/isolated.sh tests/bench/security_bench.sh build
# Ingest: swarmtwin-loadgen as robot 1 (a secure robot writes only as itself), batches of 256
# samples, unpaced (the highest rate it gets through), then paced at 20 000 samples/s in batches of
# 10 with a latency probe every 10 ms (p50/p99 of sample -> twin status, as seen by a query).
# Discovery: swarmtwin-sim with N robots (one participant each when secure) on a 1-step mission:
# wall time from start until the simulator reports it started (all its robots' writers matched).
set -euo pipefail
build=$(cd "${1:?usage: security_bench.sh BUILD_DIR [DURATION_S] [REPS]}" && pwd)
duration=${2:-4}
reps=${3:-3}
sections=${4:-ingest,latency,discovery}
want() { [[ ",$sections," == *",$1,"* ]]; }
repo=$(cd "$(dirname "$0")/../.." && pwd)
scenario="$repo/config/scenarios/scenario-1-short.json"
twin="$build/twin/service/swarmtwin-twin"
sim="$build/services/sim/swarmtwin-sim"
loadgen="$build/tests/bench/swarmtwin-loadgen"
work=$(mktemp -d /tmp/security-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT

for p in sign encrypt; do
  "$repo/scripts/make-pki" "$work/pki-$p" --robots 1-16 --protection "$p" >/dev/null
done

# shellcheck source=tests/bench/loadgen_json.sh
. "$repo/tests/bench/loadgen_json.sh"

# run_ingest MODE TAG LOADGEN_ARGS...: one fresh twin and one loadgen run; prints the loadgen log.
run_ingest() {
  local mode=$1 tag=$2
  shift 2
  local security=() env=()
  if [ "$mode" != plain ]; then
    security=(--security "$work/pki-$mode")
    env=(SWARMTWIN_SECURITY_DIR="$work/pki-$mode" SWARMTWIN_SECURITY_IDENTITY=robot-1)
  fi
  "$twin" --scenario "$scenario" --lease 600 "${security[@]}" >"$work/$tag-twin.log" 2>&1 &
  local twin_pid=$!
  env "${env[@]}" "$loadgen" --scenario "$scenario" --robots 1 --robot-id-base 1 --wait 60 "$@" \
    >"$work/$tag-loadgen.log" 2>&1 || true
  kill -TERM "$twin_pid" 2>/dev/null || true
  wait "$twin_pid" 2>/dev/null || true
  echo "$work/$tag-loadgen.log"
}

if want ingest; then
echo "== DDS Security: ingest ceiling (robot 1, batches of 256, unpaced, ${duration} s; ${reps} reps)"
printf "%-8s %-4s %14s %14s %10s\n" mode rep "offered S/s" "delivered S/s" complete
for mode in plain sign encrypt; do
  for rep in $(seq 1 "$reps"); do
    log=$(run_ingest "$mode" "ceiling-$mode-$rep" --batch 256 --rate 0 --duration "$duration" --drain-timeout 20)
    printf "%-8s %-4s %14s %14s %10s\n" "$mode" "$rep" "$(json_field "$log" offered_rate)" \
      "$(json_field "$log" delivered_rate)" "$(json_field "$log" complete)"
  done
done

fi

if want latency; then
echo
echo "== DDS Security: latency at 20 000 S/s (robot 1, batches of 10, probe every 10 ms, ${duration} s)"
printf "%-8s %-4s %12s %12s %12s %12s %10s\n" mode rep "status p50" "status p99" "query p50" "query p99" complete
for mode in plain sign encrypt; do
  for rep in $(seq 1 "$reps"); do
    log=$(run_ingest "$mode" "latency-$mode-$rep" --batch 10 --rate 20000 --duration "$duration" \
      --probe-ms 10 --monitor-ms 100 --drain-timeout 10)
    printf "%-8s %-4s %12s %12s %12s %12s %10s\n" "$mode" "$rep" \
      "$(json_field "$log" latency_status_topic_ms.p50)" "$(json_field "$log" latency_status_topic_ms.p99)" \
      "$(json_field "$log" latency_query_ms.p50)" "$(json_field "$log" latency_query_ms.p99)" \
      "$(json_field "$log" complete)"
  done
done

fi

want discovery || exit 0
echo
echo "== DDS Security: discovery of N robot participants and the twin (s from start to all matched)"
printf "%-8s %-7s %-4s %10s\n" mode robots rep "matched s"
for mode in plain encrypt; do
  for robots in 1 8 16; do
    for rep in $(seq 1 "$reps"); do
      security=()
      [ "$mode" != plain ] && security=(--security "$work/pki-$mode")
      # Without security the robots share one participant (as in every unsecured mission).
      rm -f "$work/disc-sim.log"
      "$twin" --scenario "$scenario" "${security[@]}" >"$work/disc-twin.log" 2>&1 &
      twin_pid=$!
      start=$(date +%s.%N)
      "$sim" --scenario "$scenario" --robots "$robots" --time-limit 1 --wait-for-twin 60 "${security[@]}" \
        >"$work/disc-sim.log" 2>&1 &
      sim_pid=$!
      matched="-"
      for _ in $(seq 1 6000); do
        if grep -qs "swarmtwin-sim: scenario" "$work/disc-sim.log"; then
          matched=$(python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.2f}')" "$start" "$(date +%s.%N)")
          break
        fi
        kill -0 "$sim_pid" 2>/dev/null || break
        sleep 0.01
      done
      wait "$sim_pid" 2>/dev/null || true
      kill -TERM "$twin_pid" 2>/dev/null || true
      wait "$twin_pid" 2>/dev/null || true
      printf "%-8s %-7s %-4s %10s\n" "$mode" "$robots" "$rep" "$matched"
    done
  done
done
