#!/bin/sh
# Land-vehicle aiding from the command line, as a user runs it (issue 20):
# car-odometer.yaml writes /events and the /errors of the vehicle states, the
# summary counts the updates of each aid, `navmc plot` draws aiding.png; over
# a 30 s outage the aided filter's largest horizontal outage error (ensemble
# RMS) is below half of the GNSS-only one; stationarity detected from the IMU
# gives zero-velocity updates too; the covariance analysis and export refuse
# aiding as bad input (exit 2).
# usage: vehicle_cli.sh NAVMC_BINARY SOURCE_DIR
set -u
NAVMC="$1"
SRC="$2"
W="$(mktemp -d)"
trap 'rm -rf "$W"' EXIT
fail=0
check() {  # description, then a command that must succeed
  d="$1"; shift
  if "$@"; then echo "ok   $d"; else echo "FAIL $d"; fail=1; fi
}
# car-odometer.yaml shortened to 150 s with a 30 s outage from 90 s, then any further arguments
short_run() {
  "$NAVMC" run "$SRC/scenarios/car-odometer.yaml" --set "duration=150 s" \
    --set "gnss.outages=[{start: 90 s, duration: 30 s}]" "$@"
}

short_run --trials 8 -o "$W/a.h5" >"$W/out" 2>"$W/err"
check "car-odometer run exits 0" [ $? -eq 0 ]
for a in odometer nonholonomic zero_velocity zero_angular_rate; do
  check "summary counts $a updates" grep -q "$a updates per trial" "$W/out"
done
check "/events/counts written" sh -c "h5ls '$W/a.h5/events' | grep -q '^counts '"
check "/errors/odometer_scale_factor written" sh -c "h5ls '$W/a.h5/errors' | grep -q '^odometer_scale_factor '"
check "/errors/mounting written" sh -c "h5ls '$W/a.h5/errors' | grep -q '^mounting '"
"$NAVMC" plot "$W/a.h5" -o "$W/fig" >"$W/pout" 2>"$W/perr"
check "plot exits 0" [ $? -eq 0 ]
check "aiding.png drawn" [ -s "$W/fig/aiding.png" ]

short_run --trials 8 --set filter.aiding.odometer=false --set filter.aiding.nonholonomic=false \
  --set filter.aiding.zero_velocity=false --set filter.aiding.zero_angular_rate=false -o "$W/g.h5" >"$W/gout" 2>"$W/gerr"
check "GNSS-only run exits 0" [ $? -eq 0 ]
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
ratio=$("$PY" - "$W/a.h5" "$W/g.h5" <<'PYEOF'
import sys, h5py, numpy as np
def worst(path):
    f = h5py.File(path, "r")
    t = f["time"][...]; r = f["errors/position_ned/rms"][...]
    a, b = f["outages"][0]
    inside = (t >= a) & (t < b)
    return float(np.max(np.hypot(r[inside, 0], r[inside, 1])))
print(worst(sys.argv[1]) / worst(sys.argv[2]))
PYEOF
)
check "largest outage error aided / GNSS-only = $ratio below 0.5" awk -v r="$ratio" 'BEGIN {exit !(r != "" && r + 0 < 0.5)}'

short_run --trials 2 --set filter.aiding.stationary.detection=imu -o "$W/i.h5" >"$W/iout" 2>"$W/ierr"
check "IMU stationarity detection run exits 0" [ $? -eq 0 ]
check "IMU detection gives zero-velocity updates" sh -c "grep 'zero_velocity updates per trial' '$W/iout' | awk '{exit !(\$NF > 0)}'"

"$NAVMC" budget "$SRC/scenarios/car-odometer.yaml" -o "$W/b.h5" >"$W/bout" 2>"$W/berr"
check "budget of an aided scenario is bad input (exit 2)" [ $? -eq 2 ]
"$NAVMC" export "$SRC/scenarios/car-odometer.yaml" -o "$W/e" >"$W/eout" 2>"$W/eerr"
check "export of an aided scenario is bad input (exit 2)" [ $? -eq 2 ]
exit $fail
