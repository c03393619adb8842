#!/bin/sh
# navmc export and navmc replay from the command line, as a user runs them:
# the files of both formats, the replay's run layout, and bad input (exit 2,
# one line, nothing written); and the numbers: the row counts (the outage's
# fixes left out), the increments integrated back to the truth, the replay
# equal to the run's trial.
# usage: interop_cli.sh NAVMC_BINARY SOURCE_DIR
set -u
NAVMC="$1"
SRC="$2"
S="$SRC/tests/app/data/matched_car.yaml"
# 2 min of matched_car.yaml with a 20 s GNSS outage from 50 s (the scenario
# has none): the export leaves out the fixes inside it
O="gnss.outages=[{start: 50 s, duration: 20 s}]"
W="$(mktemp -d)"
trap 'rm -rf "$W"' EXIT
fail=0
check() {  # description, then a command that must succeed
  d="$1"; shift
  if "$@"; then echo "ok   $d"; else echo "FAIL $d"; fail=1; fi
}

"$NAVMC" export "$S" --set "duration=2 min" --set "$O" --trial 2 -o "$W/k" >"$W/out" 2>"$W/err"
check "export kf-gins exits 0" [ $? -eq 0 ]
for f in imu.txt gnss.txt truth.nav kf-gins.yaml; do check "kf-gins: $f written" [ -s "$W/k/$f" ]; done
check "imu.txt has 7 columns" sh -c "head -n 1 '$W/k/imu.txt' | awk '{exit NF != 7}'"
check "truth.nav has 11 columns" sh -c "head -n 1 '$W/k/truth.nav' | awk '{exit NF != 11}'"
check "kf-gins.yaml has initpos" grep -q '^initpos: \[' "$W/k/kf-gins.yaml"
"$NAVMC" export "$S" --set "duration=2 min" --set "$O" --trial 2 --format csv -o "$W/c" >/dev/null 2>&1
check "export csv exits 0" [ $? -eq 0 ]
check "imu.csv header" sh -c "head -n 1 '$W/c/imu.csv' | grep -qx 'time,dtheta_x,dtheta_y,dtheta_z,dv_x,dv_y,dv_z'"

PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
# Numbers. Each python check prints what it measured and exits 1 if the
# assertion fails (NaN fails every comparison).
# Rows: 120 s at 100 Hz is 12000 increments (times 0.01 .. 120, uniform) and
# 12001 truth rows (every IMU epoch and t = 0); 1 Hz GNSS gives fixes at
# 1 .. 120 s less the 20 inside [50 s, 70 s): 100, none inside. The csv
# export is the same trial: its increments equal imu.txt's exactly.
check "rows: 12000 increments, 12001 truth, 120 - 20 = 100 fixes, none in the outage; csv = txt" \
  "$PY" - "$W/k" "$W/c" <<'PYEOF'
import sys, numpy as np
k, c = sys.argv[1], sys.argv[2]
imu = np.loadtxt(k + "/imu.txt"); gnss = np.loadtxt(k + "/gnss.txt"); truth = np.loadtxt(k + "/truth.nav")
imuc = np.loadtxt(c + "/imu.csv", delimiter=",", skiprows=1)
dt = np.diff(imu[:, 0])
inside = int(np.sum((gnss[:, 0] >= 50) & (gnss[:, 0] < 70)))
same = imuc.shape == imu.shape and float(np.max(np.abs(imuc - imu))) == 0.0
print("    %d increments (dt %.6g .. %.6g s), %d truth rows, %d fixes (%d inside the outage), csv equal: %s"
      % (len(imu), dt.min(), dt.max(), len(truth), len(gnss), inside, same))
sys.exit(not (len(imu) == 12000 and abs(dt.min() - 0.01) < 1e-9 and abs(dt.max() - 0.01) < 1e-9
              and len(truth) == 12001 and len(gnss) == 100 and inside == 0 and same))
PYEOF
# The increments integrate back to the truth (truth.nav) over the 120 s, with
# room for the trial's drawn sensor errors only (1-sigma over 120 s: gyro
# 10 deg/h bias + 0.5 deg/h/sqrt(s) random walk ~ 0.35 deg; accel 1 mg bias +
# random walk ~ 1.2 m/s):
# - sum of dtheta_z = truth yaw change (+180 deg: one 30 -> 210 deg turn) +
#   the Earth rate on the down axis (-15.04 deg/h sin 45 deg x 120 s =
#   -0.35 deg), within 1.5 deg (4 sigma);
# - sum of dv_x (forward) = the truth's speed change (0 -> 15 m/s; on a level
#   road the Coriolis and centripetal terms are across the velocity) within
#   5 m/s (4 sigma);
# - mean dv_z / dt = -g, normal gravity at 45 deg, 300 m (Somigliana
#   9.80620 - 3.086e-6 x 300 = 9.80527 m/s^2), within 0.04 m/s^2 (4 mg).
# A unit slip (deg, rates instead of increments), a sign or axis swap, or
# dropped samples misses by far more.
check "increments integrate back to the truth: yaw within 1.5 deg, speed 5 m/s, gravity 0.04 m/s^2" \
  "$PY" - "$W/k" <<'PYEOF'
import sys, numpy as np
k = sys.argv[1]
imu = np.loadtxt(k + "/imu.txt"); truth = np.loadtxt(k + "/truth.nav")
T = imu[-1, 0] - truth[0, 1]
yaw = np.unwrap(np.radians(truth[:, 10]))
earth = -np.degrees(7.292115e-5) * np.sin(np.radians(45)) * T
dyaw = np.degrees(yaw[-1] - yaw[0])
ez = np.degrees(imu[:, 3].sum()) - (dyaw + earth)
speed = np.hypot(truth[:, 5], truth[:, 6])
ex = imu[:, 4].sum() - (speed[-1] - speed[0])
g = 9.7803253359 * (1 + 0.00193185265241 * 0.5) / np.sqrt(1 - 0.00669437999013 * 0.5) - 3.086e-6 * 300
ez2 = imu[:, 6].sum() / T + g
print("    yaw change %.4g deg, sum dtheta_z off by %.3g deg; speed change %.4g m/s, sum dv_x off by %.3g m/s;"
      " mean f_z off -%.6g by %.3g m/s^2" % (dyaw, ez, speed[-1] - speed[0], ex, g, ez2))
sys.exit(not (abs(dyaw - 180) < 1e-6 and abs(ez) < 1.5 and abs(ex) < 5 and abs(ez2) < 0.04))
PYEOF

"$NAVMC" replay --imu "$W/k/imu.txt" --gnss "$W/k/gnss.txt" --truth "$W/k/truth.nav" --initial "$W/k/kf-gins.yaml" \
  -c "$S" -o "$W/r.h5" >"$W/rout" 2>"$W/rerr"
check "replay exits 0" [ $? -eq 0 ]
check "replay prints the final horizontal error" grep -q "final horizontal error" "$W/rout"
for d in /time /errors/position_ned/rms /errors/attitude_ned/sigma /consistency/nees_position /consistency/nis /trials/position_ned; do
  check "replay layout has $d" sh -c "h5ls '$W/r.h5$d' >/dev/null 2>&1"
done
# The replay reproduces trial 2 of `navmc run` of the same scenario (the
# export draws from the trial's own streams): every epoch's position,
# velocity and attitude error equal to 1e-7 m, 1e-9 m/s and 1e-10 rad (the
# bounds of tests/app/test_interop.cpp; measured here 3e-9 m, 7e-12 m/s,
# 6e-13 rad), and the replay fused the 100 fixes of gnss.txt. Trial 0 or 1
# differs by metres, so an off-by-one trial index or stream shows.
"$NAVMC" run "$S" --set "duration=2 min" --set "$O" --trials 3 --set output.per_trial=true -o "$W/m.h5" \
  >/dev/null 2>"$W/merr"
check "run of 3 trials with per-trial errors exits 0" [ $? -eq 0 ]
check "replay errors = run's trial 2 (1e-7 m, 1e-9 m/s, 1e-10 rad), 100 fixes fused" \
  "$PY" - "$W/m.h5" "$W/r.h5" "$W/rout" <<'PYEOF'
import sys, h5py, numpy as np
m = h5py.File(sys.argv[1], "r"); r = h5py.File(sys.argv[2], "r")
i = list(m["trials/trial"][...]).index(2)
d = [float(np.max(np.abs(m["trials/" + q][i] - r["trials/" + q][0])))
     for q in ("position_ned", "velocity_ned", "attitude_ned")]
other = float(np.max(np.abs(m["trials/position_ned"][list(m["trials/trial"][...]).index(1)] - r["trials/position_ned"][0])))
fused = "100 fixes fused" in open(sys.argv[3]).read()
print("    largest differences %.2g m, %.2g m/s, %.2g rad (trial 1: %.3g m); 100 fixes fused: %s"
      % (d[0], d[1], d[2], other, fused))
sys.exit(not (m["time"].shape == r["time"].shape and d[0] < 1e-7 and d[1] < 1e-9 and d[2] < 1e-10 and fused))
PYEOF
"$NAVMC" replay --imu "$W/c/imu.csv" --gnss "$W/c/gnss.csv" --truth "$W/c/truth.csv" -c "$S" -o "$W/rc.h5" >/dev/null 2>&1
check "replay of the csv files, initial state from the truth, exits 0" [ $? -eq 0 ]

"$NAVMC" export "$S" --set "duration=2 min" --trial 2 -o "$W/k" >/dev/null 2>"$W/err"
rc=$?
check "export over existing files without --force: exit 2, one line" [ $rc -eq 2 -a "$(wc -l <"$W/err")" -eq 1 ]
"$NAVMC" export "$S" --set "duration=2 min" --format kfgins -o "$W/x" >/dev/null 2>"$W/err"
rc=$?
check "--format typo: exit 2, one line, nothing written" sh -c "[ $rc -eq 2 ] && [ \$(wc -l <'$W/err') -eq 1 ] && [ ! -e '$W/x' ]"
"$NAVMC" export "$S" --set "duration=2 min" --trial 100000 -o "$W/y" >/dev/null 2>"$W/err"
rc=$?
check "--trial out of range: exit 2, one line" sh -c "[ $rc -eq 2 ] && [ \$(wc -l <'$W/err') -eq 1 ] && grep -q -- '--trial' '$W/err'"
printf '0.01 0 0 0 0 0 -0.098\n0.02 0 0 0 zero 0 -0.098\n' >"$W/bad.txt"
"$NAVMC" replay --imu "$W/bad.txt" --gnss "$W/k/gnss.txt" --initial "$W/k/kf-gins.yaml" -c "$S" -o "$W/b.h5" >/dev/null 2>"$W/err"
rc=$?
check "malformed IMU file: exit 2, one line naming bad.txt:2, nothing written" \
  sh -c "[ $rc -eq 2 ] && [ \$(wc -l <'$W/err') -eq 1 ] && grep -q 'bad.txt:2' '$W/err' && [ ! -e '$W/b.h5' ]"

[ $fail -eq 0 ] && echo "interop_cli: all passed"
exit $fail
