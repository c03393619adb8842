#!/bin/sh
# navmc export and navmc replay from the command line, as a user runs them:
# the files of both formats, the replay's run layout, and bad input (exit 2,
# one line, nothing written).
# usage: interop_cli.sh NAVMC_BINARY SOURCE_DIR
set -u
NAVMC="$1"
SRC="$2"
S="$SRC/tests/app/data/matched_car.yaml"
W="$(mktemp -d)"
trap 'rm -rf "$W"' EXIT
fail=0
check() {  # description, then a command that must succeed
  d="$1"; shift
  if "$@"; then echo "ok   $d"; else echo "FAIL $d"; fail=1; fi
}

"$NAVMC" export "$S" --set "duration=2 min" --trial 2 -o "$W/k" >"$W/out" 2>"$W/err"
check "export kf-gins exits 0" [ $? -eq 0 ]
for f in imu.txt gnss.txt truth.nav kf-gins.yaml; do check "kf-gins: $f written" [ -s "$W/k/$f" ]; done
check "imu.txt has 7 columns" sh -c "head -n 1 '$W/k/imu.txt' | awk '{exit NF != 7}'"
check "truth.nav has 11 columns" sh -c "head -n 1 '$W/k/truth.nav' | awk '{exit NF != 11}'"
check "kf-gins.yaml has initpos" grep -q '^initpos: \[' "$W/k/kf-gins.yaml"
"$NAVMC" export "$S" --set "duration=2 min" --trial 2 --format csv -o "$W/c" >/dev/null 2>&1
check "export csv exits 0" [ $? -eq 0 ]
check "imu.csv header" sh -c "head -n 1 '$W/c/imu.csv' | grep -qx 'time,dtheta_x,dtheta_y,dtheta_z,dv_x,dv_y,dv_z'"

"$NAVMC" replay --imu "$W/k/imu.txt" --gnss "$W/k/gnss.txt" --truth "$W/k/truth.nav" --initial "$W/k/kf-gins.yaml" \
  -c "$S" -o "$W/r.h5" >"$W/rout" 2>"$W/rerr"
check "replay exits 0" [ $? -eq 0 ]
check "replay prints the final horizontal error" grep -q "final horizontal error" "$W/rout"
for d in /time /errors/position_ned/rms /errors/attitude_ned/sigma /consistency/nees_position /consistency/nis /trials/position_ned; do
  check "replay layout has $d" sh -c "h5ls '$W/r.h5$d' >/dev/null 2>&1"
done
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
