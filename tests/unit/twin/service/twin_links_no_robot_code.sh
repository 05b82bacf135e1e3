#!/bin/sh
# The twin binary knows what robots reported, never the world: it must contain no symbol of the
# simulator, the world's physics or the robot controller (README "Folders").
binary=$1
[ -x "$binary" ] || { echo "no twin binary at $binary"; exit 2; }
# A check that could not see symbols would pass for the wrong reason: the twin's own must show.
nm -C "$binary" | grep -q 'swarmtwin::twin::TwinService' || { echo "nm shows no twin symbol in $binary"; exit 2; }
found=$(nm -C "$binary" | grep -E 'swarmtwin::(Controller|GaussianVibrationField|GriddedVibrationField|VibrationSensor|InchwormBody|Mission|sim)::' | head -5)
if [ -n "$found" ]; then
  echo "swarmtwin-twin links simulator, world or robot code:"
  echo "$found"
  exit 1
fi
echo "swarmtwin-twin links no simulator, world or robot code"
