#!/bin/sh
# Shipped scenarios that pass their own gate (navmc run S --check, the
# scenario's trial count and seed) must keep passing it (issue 31): exit 0.
# default.yaml (the main job) and car-odometer.yaml (since the gyro
# quantization entered the ZARU R, docs/LAND_VEHICLE.md).
# usage: shipped_gates.sh NAVMC_BINARY SCENARIO_DIR
set -u
NAVMC="$1"
DIR="$2"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail=0
for s in default car-odometer; do
  "$NAVMC" run "$DIR/$s.yaml" --check --quiet -o "$WORK/$s.h5" >"$WORK/$s.out" 2>&1
  rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "FAIL $s: navmc run --check exit $rc:"; cat "$WORK/$s.out"; fail=1
  else
    echo "ok   $s: $(grep -c PASS "$WORK/$s.out") checks passed"
  fi
done
exit $fail
