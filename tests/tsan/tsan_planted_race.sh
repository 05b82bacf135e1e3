#!/usr/bin/env bash
# Runs planted_race (a data race in our own listener code) under ThreadSanitizer with the project's
# suppressions and passes only if TSan reports that race with a frame of planted_race.cpp: proof
# that tests/tsan.supp hides Fast DDS's and libstdc++'s reports and not ours.
# usage: tsan_planted_race.sh PLANTED_RACE_BINARY SUPPRESSIONS_FILE
set -uo pipefail
binary=$1
suppressions=$2
log=$(mktemp)
trap 'rm -f "$log"' EXIT
TSAN_OPTIONS="halt_on_error=0:exitcode=66:suppressions=$suppressions" timeout 120 "$binary" >"$log" 2>&1
code=$?
if grep -q "WARNING: ThreadSanitizer: data race" "$log" && grep -q "planted_race.cpp" "$log"; then
  echo "ok: TSan reported the planted race in our listener (exit $code) with $suppressions in force"
  grep -m1 -A12 "WARNING: ThreadSanitizer: data race" "$log"
  exit 0
fi
echo "FAIL: TSan did not report the race planted in planted_race.cpp (exit $code); its output:"
cat "$log"
exit 1
