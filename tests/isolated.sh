#!/bin/sh
# Runs a command inside a private network and mount namespace: only a loopback interface, and a
# private /dev/shm for Fast DDS shared memory. Where unshare is not allowed (no root, a container
# without CAP_SYS_ADMIN), falls back to a domain id of its own so that tests do not meet.
if [ "$(id -u)" = 0 ] && unshare -n -m true 2>/dev/null; then
  exec unshare -n -m sh -c 'mount --make-rprivate / && mount -t tmpfs tmpfs /dev/shm && ip link set lo up && exec "$@"' isolated "$@"
fi
echo "isolated.sh: no private namespace here; using a unique DDS domain id instead" >&2
SWARMTWIN_DOMAIN_ID=$(( ($$ % 200) + 20 ))
export SWARMTWIN_DOMAIN_ID
exec "$@"
