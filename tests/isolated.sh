#!/bin/sh
# Runs a command inside a private network and mount namespace: only a loopback interface, and a
# private /dev/shm for Fast DDS shared memory.
# As root (CI, scripts/test) the namespace is required: where it cannot be made (a container
# without CAP_SYS_ADMIN, no unshare) the test fails here, naming why, instead of running on the
# host's network where tests could meet each other or send off the host. Without root there is no
# namespace to be had: the command runs on the host with a DDS domain id of its own, said on stderr.
if [ "$(id -u)" = 0 ]; then
  if ! why=$(unshare -n -m true 2>&1); then
    echo "isolated.sh: as root, but no private network and mount namespace can be made" \
      "(unshare -n -m: ${why:-failed}); refusing to run $1 on the host's network" >&2
    exit 1
  fi
  exec unshare -n -m sh -c '
    fail() { echo "isolated.sh: in the private namespace, $1 failed; refusing to run the test" >&2; exit 1; }
    mount --make-rprivate / || fail "mount --make-rprivate /"
    mount -t tmpfs tmpfs /dev/shm || fail "mounting a private /dev/shm"
    ip link set lo up || fail "ip link set lo up"
    exec "$@"' isolated "$@"
fi
echo "isolated.sh: not root, so no private namespace; using a unique DDS domain id on the host's network" >&2
SWARMTWIN_DOMAIN_ID=$(( ($$ % 200) + 20 ))
export SWARMTWIN_DOMAIN_ID
exec "$@"
