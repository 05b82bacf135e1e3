#!/usr/bin/env bash
# Discovery across hosts: simple discovery (unicast initial peers) against Fast DDS's Discovery Server
# (a server on host 0 and a backup server on host 1), for N participants spread over H hosts of the
# multi-host test bed, in one run. Prints a table; never fails on a number.
#
#   tests/multihost/discovery_bench.sh BUILD_DIR [COUNTS=100,500,1000] [HOSTS=10] [TIMEOUT_S=90] [MODES=simple,ds]
#
# Per case a fresh bed (testbed.sh) is built. The participants are swarmtwin-discovery-probe
# processes, one per host: one twin participant on host 0 with a reader of robot/state, and N-1
# robot participants, spread evenly over the H hosts, each with a writer of robot/state (the
# twin's own QoS). All start at the same t0. Measured:
#   created_s     t0 -> the last participant of any process created
#   discovered_s  t0 -> every robot's writer matched the twin's reader and the twin's reader matched
#                 all N-1 writers (the slowest process); "timeout (D/N)" if not within TIMEOUT_S
#   bytes, pkts   Ethernet bytes and frames all hosts sent from t0 until then (testbed.sh's veth
#                 counters): the discovery traffic, servers included
#   srv pkts      of those, the packets to the Discovery Servers' port (UDP 11811, hosts 0 and 1)
#   idle B/s      what they send per second for the 5 s after that (announcements, lease upkeep),
#   srv p/s       and the packets per second to the servers' port then
#   RSS KiB       resident memory per robot participant (their processes' RSS / participants)
# Modes: simple; ds (server on host 0 + BACKUP server on host 1, as config/dds/ profiles);
# ds2 (the same with a plain SERVER on host 1: what the backup's database costs).
# Simple discovery probes ceil((N-1)/H)+1 participant slots per host (maxInitialPeersRange); at most
# 120 fit in one domain's port range per host.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

if [ "${1:-}" = "--case" ]; then
  # Inside the bed: one case. Arguments: BUILD MODE COUNT TIMEOUT OUT
  build=$2 mode=$3 count=$4 timeout=$5 out=$6
  probe="$build/tests/multihost/swarmtwin-discovery-probe"
  hosts=$MULTIHOST_HOSTS
  pids=()
  # Packets to the servers' port (UDP 11811) on hosts 0 and 1, counted by nftables in those hosts.
  for k in 0 1; do
    [ "$k" -lt "$hosts" ] || continue
    "$MULTIHOST_ON" "$k" nft -f - <<'NFT'
table inet bench {
  counter to_server {}
  chain in {
    type filter hook input priority 0;
    udp dport 11811 counter name to_server
  }
}
NFT
  done
  server_packets() {
    local sum=0 n
    for k in 0 1; do
      [ "$k" -lt "$hosts" ] || continue
      n=$("$MULTIHOST_ON" "$k" nft list counter inet bench to_server | awk '/packets/ { print $2 }')
      sum=$((sum + n))
    done
    echo "$sum"
  }
  if [ "$mode" = ds ] || [ "$mode" = ds2 ]; then
    export SWARMTWIN_DISCOVERY=ds
    # ds2: the second server is a plain SERVER (no backup database), to see what the backup costs.
    [ "$mode" = ds2 ] && sed -i 's/>BACKUP</>SERVER</' "$MULTIHOST_DIR/h1/fastdds.xml"
    (cd "$MULTIHOST_DIR/h0" && exec "$MULTIHOST_ON" 0 fastdds discovery \
        -x "swarmtwin_ds_server@$MULTIHOST_DIR/h0/fastdds.xml" >"$out.server0.log" 2>&1) &
    pids+=($!)
    if [ "$hosts" -gt 1 ]; then
      (cd "$MULTIHOST_DIR/h1" && exec "$MULTIHOST_ON" 1 fastdds discovery \
          -x "swarmtwin_ds_backup@$MULTIHOST_DIR/h1/fastdds.xml" >"$out.server1.log" 2>&1) &
      pids+=($!)
    fi
    sleep 2
  fi
  read -r b0 p0 < <("$MULTIHOST_TRAFFIC")
  s0=$(server_packets)
  t0=$(date +%s%N)
  robots=$((count - 1))
  "$MULTIHOST_ON" 0 "$probe" --role twin --participants 1 --expect-writers "$robots" \
    --t0-ns "$t0" --timeout "$timeout" --name twin >"$out.p-twin.json" 2>"$out.p-twin.log" &
  pids+=($!)
  nproc_logs=("$out.p-twin.json")
  for k in $(seq 0 $((hosts - 1))); do
    n=$(( robots / hosts + (k < robots % hosts ? 1 : 0) ))
    [ "$n" -gt 0 ] || continue
    "$MULTIHOST_ON" "$k" "$probe" --role robot --participants "$n" --expect-readers 1 \
      --t0-ns "$t0" --timeout "$timeout" --name "h$k-robot" >"$out.p-h$k.json" 2>"$out.p-h$k.log" &
    pids+=($!)
    nproc_logs+=("$out.p-h$k.json")
  done
  # Every probe prints its line when done or at its timeout; wait for all lines (bounded).
  deadline=$(( $(date +%s) + ${timeout%.*} + 60 ))
  while :; do
    ready=0
    for f in "${nproc_logs[@]}"; do [ -s "$f" ] && ready=$((ready + 1)); done
    [ "$ready" -eq "${#nproc_logs[@]}" ] && break
    [ "$(date +%s)" -ge "$deadline" ] && break
    sleep 0.2
  done
  read -r b1 p1 < <("$MULTIHOST_TRAFFIC")
  s1=$(server_packets)
  sleep 5
  read -r b2 p2 < <("$MULTIHOST_TRAFFIC")
  s2=$(server_packets)
  python3 - "$mode" "$count" "$hosts" "$((b1 - b0))" "$((p1 - p0))" "$(( (b2 - b1) / 5 ))" "$((s1 - s0))" "$(( (s2 - s1) / 5 ))" "${nproc_logs[@]}" <<'EOF'
import json, sys
mode, count, hosts, bytes_, pkts, idle, srv, srv_idle = sys.argv[1:9]
rows = []
for f in sys.argv[9:]:
    try:
        rows.append(json.loads(open(f).read().strip().splitlines()[-1]))
    except Exception:
        rows.append(None)
ok = all(r is not None and r["matched_s"] is not None for r in rows)
done = sum(r["done"] for r in rows if r)
created = max((r["created_s"] for r in rows if r), default=float("nan"))
disc = ("%.2f" % max(r["matched_s"] for r in rows)) if ok else "timeout (%d/%s)" % (done, count)
robots = [r for r in rows if r and r["role"] == "robot"]
rss = sum(r["rss_kib"] for r in robots) / max(1, sum(r["participants"] for r in robots))
if not ok:
    open(sys.argv[9].rsplit(".p-", 1)[0] + ".timed-out", "w").close()
print("%-7s %6s %5s %9.2f %16s %9.1f %9s %10s %9s %8s %9.0f" % (
    mode, count, hosts, created, disc, int(bytes_) / 1e6, pkts, srv, idle, srv_idle, rss))
EOF
  # Stop everything, bounded: SIGTERM, then after 10 s SIGKILL (an overloaded participant may take
  # long to say goodbye to every peer).
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for _ in $(seq 1 100); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ $alive -eq 0 ] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  exit 0
fi

build=$(cd "${1:?usage: discovery_bench.sh BUILD_DIR [COUNTS] [HOSTS] [TIMEOUT_S] [MODES]}" && pwd)
counts=${2:-100,500,1000}
hosts=${3:-10}
timeout=${4:-90}
modes=${5:-simple,ds}
[ -x "$build/tests/multihost/swarmtwin-discovery-probe" ] || { echo "discovery_bench.sh: build swarmtwin_discovery_probe first" >&2; exit 2; }
command -v fastdds >/dev/null || { echo "discovery_bench.sh: no 'fastdds' tool (Debian package fastdds-tools)" >&2; exit 2; }
work=$(mktemp -d /tmp/discovery-bench.XXXXXX)
[ -n "${DISCOVERY_BENCH_KEEP:-}" ] && echo "discovery_bench.sh: logs kept in $work" || trap 'rm -rf "$work"' EXIT
ulimit -n 65536 2>/dev/null || true

echo "== discovery: N participants (1 twin + N-1 robots) over $hosts hosts, timeout ${timeout} s"
printf "%-7s %6s %5s %9s %16s %9s %9s %10s %9s %8s %9s\n" mode N hosts created_s discovered_s "MB sent" pkts "srv pkts" "idle B/s" "srv p/s" "RSS KiB"
for count in ${counts//,/ }; do
  for mode in ${modes//,/ }; do
    # A mode that did not finish at a smaller N is not run at a larger one (it only gets worse, and
    # the machine is shared): the row says so.
    if ls "$work"/"$mode"-*.timed-out >/dev/null 2>&1; then
      printf "%-7s %6s %5s %9s %16s\n" "$mode" "$count" "$hosts" - "skipped (timed out at a smaller N)"
      continue
    fi
    range=$(( (count - 1 + hosts - 1) / hosts + 2 ))
    [ "$range" -gt 120 ] && range=120
    timeout -s TERM $((timeout + 120)) "$here/testbed.sh" --hosts "$hosts" --peers-range "$range" --dir "$work/bed-$mode-$count" -- \
      "$here/discovery_bench.sh" --case "$build" "$mode" "$count" "$timeout" "$work/$mode-$count" \
      || echo "$mode $count: the case failed (exit $?)"
  done
done
