#!/usr/bin/env bash
# A multi-host test bed on one machine: N network namespaces ("hosts") joined by a bridge, so that
# DDS participants on different hosts talk over real UDP between real interfaces, as on a network.
#
#   tests/multihost/testbed.sh [--hosts N] [--peers-range R] [--dir D] -- COMMAND [ARGS...]
#
# Builds the bed, runs COMMAND in the bridge's namespace with the environment below, tears the bed
# down on exit (also on failure or a signal) and exits with COMMAND's status.
#   MULTIHOST_DIR     the bed's directory: hK/fastdds.xml (host K's Fast DDS profile), hK/shm
#   MULTIHOST_HOSTS   N
#   MULTIHOST_ON      tests/multihost/on-host: `"$MULTIHOST_ON" K CMD...` runs CMD on host K
#   MULTIHOST_TRAFFIC tests/multihost/traffic: prints "BYTES PACKETS" sent by all hosts so far
#
# Layout (nothing touches the machine's own network namespace or its interfaces):
#   - The script re-executes itself under `unshare -n -m`: a fresh network namespace (which holds
#     the bridge mhbr0 and nothing else: it has no route anywhere) and a private mount namespace (its
#     /run/netns is a tmpfs of its own, so the hosts' names are invisible outside and die with it).
#   - Host K is the named namespace mh-hK inside it, reached by a veth pair created in the bridge's
#     namespace with its far end moved straight into mh-hK (never into the root namespace): eth0 with
#     198.51.100.(10+K)/24 (TEST-NET-2, a documentation range that exists only inside the bed), and lo
#     up. IPv6 is off everywhere, so the only traffic on the wires is what the programs send.
#   - Each host has its own /dev/shm (hK/shm, bind-mounted by on-host for every process of host K), so
#     Fast DDS's shared memory never joins two hosts: between hosts only UDP crosses.
#   - hK/fastdds.xml is generated from config/dds/fastdds-network.xml by make_profiles.py: host K's
#     address in the whitelist and the metatraffic locator, every host in initialPeersList (simple
#     discovery with unicast peers, no multicast), and the Discovery Server client and server profiles
#     (SWARMTWIN_DISCOVERY=ds; servers on hosts 0 and 1).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)

hosts=3
peers_range=32
dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --hosts) hosts=$2; shift 2 ;;
    --peers-range) peers_range=$2; shift 2 ;;
    --dir) dir=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "testbed.sh: unknown option '$1' (valid: --hosts N, --peers-range R, --dir D, -- COMMAND)" >&2; exit 2 ;;
  esac
done
[ $# -gt 0 ] || { echo "testbed.sh: no COMMAND after --" >&2; exit 2; }
if ! [[ "$hosts" =~ ^[0-9]+$ ]] || [ "$hosts" -lt 1 ] || [ "$hosts" -gt 200 ]; then
  echo "testbed.sh: --hosts: expected an integer in [1, 200], got '$hosts'" >&2; exit 2
fi
if ! [[ "$peers_range" =~ ^[0-9]+$ ]] || [ "$peers_range" -lt 1 ] || [ "$peers_range" -gt 120 ]; then
  echo "testbed.sh: --peers-range: expected an integer in [1, 120] (participant slots per host), got '$peers_range'" >&2; exit 2
fi
[ "$(id -u)" = 0 ] || { echo "testbed.sh: needs root (network namespaces)" >&2; exit 77; }

if [ "${MULTIHOST_INSIDE:-}" != "$$" ]; then
  # Outside: enter the bed's own network and mount namespaces and start again there. The child
  # recognizes itself by its pid (unshare execs, so the pid stays the same).
  exec unshare -n -m bash -c 'export MULTIHOST_INSIDE=$$; exec "$0" "$@"' "$0" \
    --hosts "$hosts" --peers-range "$peers_range" ${dir:+--dir "$dir"} -- "$@"
fi

mount --make-rprivate /
mkdir -p /run/netns
mount -t tmpfs -o size=1m tmpfs /run/netns
own_dir=0
if [ -z "$dir" ]; then dir=$(mktemp -d /tmp/multihost.XXXXXX); own_dir=1; fi
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)

teardown() {
  local status=$?
  trap - EXIT INT TERM
  [ -n "${command_pid:-}" ] && kill -TERM "$command_pid" 2>/dev/null || true
  # Every process still on a host is ended (by the pids in the hosts' namespaces), then the hosts.
  for k in $(seq 0 $((hosts - 1))); do
    for pid in $(ip netns pids "mh-h$k" 2>/dev/null); do kill -TERM "$pid" 2>/dev/null || true; done
  done
  sleep 0.2
  for k in $(seq 0 $((hosts - 1))); do
    for pid in $(ip netns pids "mh-h$k" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
    umount "$dir/h$k/shm" 2>/dev/null || true
    ip netns del "mh-h$k" 2>/dev/null || true
  done
  ip link del mhbr0 2>/dev/null || true
  [ $own_dir -eq 1 ] && rm -rf "$dir"
  exit $status
}
trap teardown EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
ip link set lo up
ip link add mhbr0 type bridge
ip link set mhbr0 up
for k in $(seq 0 $((hosts - 1))); do
  ns="mh-h$k"
  ip netns add "$ns"
  ip netns exec "$ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
  ip link add "mhv$k" type veth peer name eth0 netns "$ns"
  ip link set "mhv$k" master mhbr0 up
  ip netns exec "$ns" ip link set lo up
  ip netns exec "$ns" ip addr add "198.51.100.$((10 + k))/24" dev eth0
  ip netns exec "$ns" ip link set eth0 up
  mkdir -p "$dir/h$k/shm"
  mount -t tmpfs -o size=512m tmpfs "$dir/h$k/shm"
done
python3 "$here/make_profiles.py" --network "$repo/config/dds/fastdds-network.xml" \
  --hosts "$hosts" --peers-range "$peers_range" --out "$dir"

# Every host's link is up before the command starts.
for k in $(seq 0 $((hosts - 1))); do
  for try in $(seq 1 50); do
    [ "$(ip netns exec "mh-h$k" cat /sys/class/net/eth0/operstate)" = up ] && break
    [ "$try" = 50 ] && { echo "testbed.sh: host $k: eth0 is not up after 5 s" >&2; exit 1; }
    sleep 0.1
  done
done

export MULTIHOST_DIR="$dir" MULTIHOST_HOSTS="$hosts"
export MULTIHOST_ON="$here/on-host" MULTIHOST_TRAFFIC="$here/traffic"
# In the background, so that a signal to this script runs the teardown at once (bash defers traps
# while a foreground child runs).
set +e
"$@" &
command_pid=$!
wait "$command_pid"
status=$?
set -e
exit $status
