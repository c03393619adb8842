#!/bin/sh
# Land-vehicle aiding from the command line, as a user runs it (issue 20):
# car-odometer.yaml writes /events and the /errors of the vehicle states, the
# summary counts the updates of each aid, `navmc plot` draws aiding.png; over
# a 30 s outage the aided filter's largest horizontal outage error (ensemble
# RMS) is below half of the GNSS-only one; stationarity detected from the IMU
# gives zero-velocity updates too; the covariance analysis and export refuse
# aiding as bad input (exit 2). The updates per trial are the scenario's
# duration x rate and static time x rate.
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
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
# Updates per trial, from the scenario alone: the odometer (10 Hz) and the
# NHC (filter.aiding.rate 10 Hz) at every aid epoch of the 150 s, 1500 each;
# ZUPT and ZARU (scenario detection, 10 Hz) in the 60 s static segment at the
# start only, 600 each (the end's static segment is cut off). Margin: 2 for
# the first/last epoch. The summary's values equal /events/counts summed
# over the epochs / its trials attribute (to the 0.1 printed), every 1 s
# interval after the first holds 10 x 8 odometer and NHC updates, and no
# ZUPT/ZARU lies after 60 s (a detection that leaks into motion shows).
check "updates per trial: 1500 odometer and NHC, 600 ZUPT and ZARU (+-2), = /events/counts, none moving" \
  "$PY" - "$W/a.h5" "$W/out" <<'PYEOF'
import sys, re, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
c = f["events/counts"][...]; t = f["time"][...]; n = int(f["events/counts"].attrs["trials"])
out = open(sys.argv[2]).read()
names = ("odometer", "nonholonomic", "zero_velocity", "zero_angular_rate")
printed = [float(re.search(a + r" updates per trial\s+([0-9.]+)", out).group(1)) for a in names]
h5 = c.sum(axis=0) / n
want = (1500, 1500, 600, 600)
moving = int(c[t > 60.5, 2:].sum())
per_s = sorted(set(c[1:, 0]) | set(c[1:, 1]))
print("    printed %s, /events/counts %s per trial (%d trials), odometer/NHC per 1 s interval %s, ZUPT/ZARU after 60 s %d"
      % (printed, list(h5), n, per_s, moving))
sys.exit(not (n == 8 and all(abs(p - w) <= 2 for p, w in zip(printed, want))
              and all(abs(p - h) <= 0.05 for p, h in zip(printed, h5)) and per_s == [80] and moving == 0))
PYEOF
"$NAVMC" plot "$W/a.h5" -o "$W/fig" >"$W/pout" 2>"$W/perr"
check "plot exits 0" [ $? -eq 0 ]
check "aiding.png drawn" [ -s "$W/fig/aiding.png" ]

short_run --trials 8 --set filter.aiding.odometer=false --set filter.aiding.nonholonomic=false \
  --set filter.aiding.zero_velocity=false --set filter.aiding.zero_angular_rate=false -o "$W/g.h5" >"$W/gout" 2>"$W/gerr"
check "GNSS-only run exits 0" [ $? -eq 0 ]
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
# IMU detection: one ZUPT per stationary 1 s window (the default window), so
# the 60 s at rest give at most 60 per trial, and at least 54 (a window
# straddling the start of motion, or the first, may fail the test); none
# after 60 s: the odometer's speed vetoes the windows of cruising at constant
# speed, which pass the IMU test (docs: without that veto 470 windows per
# trial where 216 s are at rest).
check "IMU detection: 54 .. 60 ZUPTs per trial, none after the 60 s at rest" \
  "$PY" - "$W/i.h5" "$W/iout" <<'PYEOF'
import sys, re, h5py
f = h5py.File(sys.argv[1], "r")
c = f["events/counts"][...]; t = f["time"][...]
z = float(re.search(r"zero_velocity updates per trial\s+([0-9.]+)", open(sys.argv[2]).read()).group(1))
moving = int(c[t > 60.5, 2].sum())
print("    %g zero_velocity updates per trial, %d after 60 s" % (z, moving))
sys.exit(not (54 <= z <= 60 and moving == 0))
PYEOF

"$NAVMC" budget "$SRC/scenarios/car-odometer.yaml" -o "$W/b.h5" >"$W/bout" 2>"$W/berr"
check "budget of the aided car exits 0" [ $? -eq 0 ]
check "the budget names the vehicle's sources" sh -c "h5ls '$W/b.h5/budget/position_ned' | grep -q 'vehicle.constraint_noise' && grep -q 'vehicle\.' '$W/bout'"
"$NAVMC" budget "$SRC/scenarios/car-odometer.yaml" --set filter.aiding.stationary.detection=imu -o "$W/bi.h5" \
  >"$W/biout" 2>"$W/bierr"
rc=$?
check "budget with IMU stationarity detection is bad input (exit 2, names the key, writes nothing)" \
  sh -c "[ $rc -eq 2 ] && grep -q 'detection' '$W/bierr' && [ ! -e '$W/bi.h5' ]"
"$NAVMC" export "$SRC/scenarios/car-odometer.yaml" -o "$W/e" >"$W/eout" 2>"$W/eerr"
check "export of an aided scenario is bad input (exit 2)" [ $? -eq 2 ]
exit $fail
