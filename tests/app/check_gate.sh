#!/bin/sh
# The consistency gate on the real binary (issue "Consistency checks"):
#  1. matched.yaml --check (default gate): exit 0, every check PASS;
#  2. the same with the filter's gyro noise PSD ten times too small
#     (root-PSD / sqrt(10)): exit 1, the output names the failing check
#     (the attitude ANEES) and its first failing epochs;
#  3. declared.yaml (matched.yaml + a checks: block of every kind, evaluated
#     without --check): exit 0;
#  4. a malformed checks: block: exit 2, one stderr line with file:line and key path.
# usage: check_gate.sh NAVMC_BINARY CHECKS_DIR
set -u
NAVMC="$1"
DIR="$2"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail=0

# matched.yaml: gyro noise 0.3 deg/sqrt(h); PSD / 10 = (0.3 / sqrt(10))^2.
GYRO_NOISE_PSD_TENTH="0.0948683 deg/sqrt(h)"

run() {  # run NAME ARGS...: stdout+stderr in $WORK/NAME.out, status in $rc
  name="$1"; shift
  "$NAVMC" run "$@" -o "$WORK/$name.h5" --quiet >"$WORK/$name.out" 2>&1
  rc=$?
}
expect() {  # expect NAME PATTERN: the output of NAME contains PATTERN (grep -E)
  if ! grep -Eq -- "$2" "$WORK/$1.out"; then
    echo "FAIL $1: output lacks /$2/:"; cat "$WORK/$1.out"; fail=1
  fi
}
status() {  # status NAME EXPECTED
  if [ "$rc" -ne "$2" ]; then
    echo "FAIL $1: exit status $rc, expected $2:"; cat "$WORK/$1.out"; fail=1
  else
    echo "ok   $1: exit status $rc"
  fi
}

run matched "$DIR/matched.yaml" --check
status matched 0
expect matched "PASS  nees position: "
expect matched "PASS  nees velocity: "
expect matched "PASS  nees attitude: "
expect matched "PASS  mean_nis: "
expect matched "all 4 checks passed"
sed -n '/^checks/,$p' "$WORK/matched.out"

run overconfident "$DIR/matched.yaml" --check --set "filter.model.imu.gyro.noise=$GYRO_NOISE_PSD_TENTH"
status overconfident 1
expect overconfident "FAIL  nees attitude: [0-9.]+% of [0-9]+ epochs inside \(required >= 85.0%\)"
expect overconfident "overconfident"
expect overconfident "first failing epochs: t = [0-9.]+ s"
expect overconfident "checks FAILED"
sed -n '/^checks/,$p' "$WORK/overconfident.out"

run declared "$DIR/declared.yaml"
status declared 0
expect declared "checks \(scenario's checks block\)"
for label in "nees position" "nees attitude" "nis: " "mean_nis: " "rms position_ned horizontal" \
             "rms_over_sigma position_ned" "rms_over_sigma attitude_ned"; do
  expect declared "PASS  $label"
done
sed -n '/^checks/,$p' "$WORK/declared.out"

"$NAVMC" run "$DIR/bad_checks.yaml" -o "$WORK/bad.h5" --quiet --check >"$WORK/bad.out" 2>"$WORK/bad.err"
rc=$?
status bad_block 2
if [ "$(wc -l <"$WORK/bad.err")" -ne 1 ] || ! grep -Eq -- "bad_checks.yaml:[0-9]+: checks\[1\]\.below: " "$WORK/bad.err"; then
  echo "FAIL bad_block: expected one line naming bad_checks.yaml:LINE: checks[1].below:"; cat "$WORK/bad.err"; fail=1
else
  echo "ok   bad_block: $(cat "$WORK/bad.err")"
fi
[ -e "$WORK/bad.h5" ] && { echo "FAIL bad_block: wrote a result file"; fail=1; }
exit $fail
