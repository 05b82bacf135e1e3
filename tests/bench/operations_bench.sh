#!/usr/bin/env bash
# What the twin's events and alarms (twin/model/operations.hpp) cost its ingest, measured in one
# run on the same load: the twin evaluating them every 0.1 s (the default) against the twin
# evaluating them once in 10^6 s (effectively never), interleaved rep by rep so that a slow moment
# of the machine falls on both. Prints tables; never fails on a number.
#
#   tests/bench/operations_bench.sh BUILD_DIR [DURATION_S=4] [REPS=3] [ROBOTS=1000]
#
# Run it inside a private namespace: tests/isolated.sh tests/bench/operations_bench.sh build
# Load: swarmtwin-loadgen with ROBOTS robots (every evaluation walks every robot), batches of 256,
# unpaced (the ceiling), then paced at 200 000 samples/s, where the twin's CPU per sample is the
# measure (from /proc: its user + system time over the run, per sample delivered).
set -euo pipefail
build=$(cd "${1:?usage: operations_bench.sh BUILD_DIR [DURATION_S] [REPS] [ROBOTS]}" && pwd)
duration=${2:-4}
reps=${3:-3}
robots=${4:-1000}
repo=$(cd "$(dirname "$0")/../.." && pwd)
scenario="$repo/config/scenarios/scenario-1-short.json"
twin="$build/twin/service/swarmtwin-twin"
loadgen="$build/tests/bench/swarmtwin-loadgen"
work=$(mktemp -d /tmp/operations-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
ticks=$(getconf CLK_TCK)

# shellcheck source=tests/bench/loadgen_json.sh
. "$repo/tests/bench/loadgen_json.sh"

# run PERIOD TAG LOADGEN_ARGS...: one fresh twin and one loadgen run; prints "LOG CPU_SECONDS".
run() {
  local period=$1 tag=$2
  shift 2
  "$twin" --scenario "$scenario" --lease 600 --operations-period "$period" >"$work/$tag-twin.log" 2>&1 &
  local twin_pid=$!
  "$loadgen" --scenario "$scenario" --robots "$robots" --robot-id-base 1 --wait 60 "$@" >"$work/$tag-loadgen.log" 2>&1 || true
  local cpu
  cpu=$(awk -v t="$ticks" '{ print ($14 + $15) / t }' "/proc/$twin_pid/stat")
  kill -TERM "$twin_pid" 2>/dev/null || true
  wait "$twin_pid" 2>/dev/null || true
  echo "$work/$tag-loadgen.log $cpu"
}

echo "== events and alarms: the twin's ingest ceiling ($robots robots, batches of 256, unpaced, ${duration} s; ${reps} reps)"
printf "%-10s %-4s %14s %14s %10s\n" operations rep "offered S/s" "delivered S/s" complete
for rep in $(seq 1 "$reps"); do
  for mode in on off; do
    period=$([ $mode = on ] && echo 0.1 || echo 1000000)
    read -r log cpu < <(run "$period" "ceiling-$mode-$rep" --batch 256 --rate 0 --duration "$duration" --drain-timeout 30)
    printf "%-10s %-4s %14s %14s %10s\n" "$mode" "$rep" "$(json_field "$log" offered_rate)" \
      "$(json_field "$log" delivered_rate)" "$(json_field "$log" complete)"
  done
done

echo
echo "== events and alarms: the twin's CPU per sample at 200 000 S/s ($robots robots, batches of 256, ${duration} s)"
printf "%-10s %-4s %14s %12s %14s\n" operations rep "delivered S/s" "twin CPU s" "CPU/sample us"
for rep in $(seq 1 "$reps"); do
  for mode in on off; do
    period=$([ $mode = on ] && echo 0.1 || echo 1000000)
    read -r log cpu < <(run "$period" "paced-$mode-$rep" --batch 256 --rate 200000 --duration "$duration" --drain-timeout 30)
    delivered=$(json_field "$log" delivered)
    per=$(python3 -c "import sys; d=sys.argv[2]; print('-' if d in ('-','0') else f'{float(sys.argv[1])/float(d)*1e6:.3f}')" "$cpu" "$delivered")
    printf "%-10s %-4s %14s %12s %14s\n" "$mode" "$rep" "$(json_field "$log" delivered_rate)" "$cpu" "$per"
  done
done
