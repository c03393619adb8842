#!/bin/sh
# navmc budget and the covariance sweep from the command line, as a user runs
# them: the documented HDF5 layout and CSV, the summary, the plots, and bad
# input (exit 2, one line naming the key, nothing written).
# usage: budget_cli.sh NAVMC_BINARY SOURCE_DIR
set -u
NAVMC="$1"
SRC="$2"
S="$SRC/tests/engine/data/budget_matched.yaml"
W="$(mktemp -d)"
trap 'rm -rf "$W"' EXIT
fail=0
check() {  # description, then a command that must succeed
  d="$1"; shift
  if "$@"; then echo "ok   $d"; else echo "FAIL $d"; fail=1; fi
}

"$NAVMC" budget "$S" -o "$W/b.h5" >"$W/out" 2>"$W/err"
check "budget exits 0" [ $? -eq 0 ]
check "budget writes the HDF5 file and the CSV beside it" [ -f "$W/b.h5" -a -f "$W/b.csv" ]
check "summary has the horizontal line and the ratio" grep -q "horizontal, final" "$W/out"
check "summary names sources with shares" grep -q "gnss.position_noise [0-9.]*%" "$W/out"
for d in /time /covariance/position_ned/true /covariance/position_ned/filter /covariance/attitude_ned/mean \
         /covariance/expected_nees_position /budget/position_ned/imu.gyro.bias_instability /outages; do
  check "layout has $d" sh -c "h5ls '$W/b.h5$d' >/dev/null 2>&1"
done
check "CSV header" sh -c "head -n 1 '$W/b.csv' | grep -qx 'quantity,component,unit,source,variance,share_percent'"
check "CSV has the horizontal total" grep -q "^position_ned,horizontal,m^2,total," "$W/b.csv"

"$NAVMC" budget "$S" -o "$W/b.h5" >/dev/null 2>"$W/err"
rc=$?
check "existing output without --force: exit 2, one line" [ $rc -eq 2 -a "$(wc -l <"$W/err")" -eq 1 ]

"$NAVMC" budget "$S" -o "$W/v.h5" --set filter.discretization=van_loan --set filter.states=biases \
  --set filter.bias_model=random_walk >/dev/null 2>"$W/err"
rc=$?
check "van_loan: exit 2, one line naming filter.discretization, nothing written" \
  sh -c "[ $rc -eq 2 ] && [ \$(wc -l <'$W/err') -eq 1 ] && grep -q 'filter.discretization' '$W/err' && [ ! -e '$W/v.h5' ] && [ ! -e '$W/v.csv' ]"

"$NAVMC" budget "$S" -o "$W/k.h5" --set imu.accel.noize=1 >/dev/null 2>"$W/err"
rc=$?
check "unknown key: exit 2, one line with file:line, nothing written" \
  sh -c "[ $rc -eq 2 ] && [ \$(wc -l <'$W/err') -eq 1 ] && grep -q 'noize' '$W/err' && [ ! -e '$W/k.h5' ]"

"$NAVMC" sweep "$S" --method covariance --vary "imu.gyro.bias_instability.sigma=1 deg/h,3 deg/h,10 deg/h" \
  --target "max_outage_horizontal_error=5 m" -o "$W/s.h5" >"$W/sout" 2>"$W/serr"
check "covariance sweep exits 0" [ $? -eq 0 ]
check "covariance sweep table has the dominant source" sh -c "head -n 1 '$W/s.csv' | grep -q dominant_source"
check "covariance sweep points are budgets" sh -c "h5ls '$W/s.h5/points/000/budget/position_ned' >/dev/null 2>&1"
"$NAVMC" sweep "$S" --method montecarlo --vary "imu.gyro.noise=0.1 deg/sqrt(h)" -o "$W/t.h5" >/dev/null 2>"$W/err"
rc=$?
check "--method typo: exit 2, one line" sh -c "[ $rc -eq 2 ] && [ \$(wc -l <'$W/err') -eq 1 ] && grep -q 'method' '$W/err'"

"$NAVMC" plot "$W/b.h5" -o "$W/plots" >"$W/pout" 2>&1
check "navmc plot draws the stacked budget and the bars" [ -s "$W/plots/budget_time.png" -a -s "$W/plots/budget_bars.png" ]

[ $fail -eq 0 ] && echo "budget_cli: all passed"
exit $fail
