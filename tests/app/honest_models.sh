#!/bin/sh
# The filter models of issue 17 on the real binary, each against the gate
# (navmc run --check, the default checks: position, velocity and attitude
# ANEES inside their 95% interval at >= 85% of epochs, mean NIS inside):
#  1. honest/gm_matched.yaml: turn-on bias + Gauss-Markov instability + noise,
#     filter.bias_model: gauss_markov (the truth's model): exit 0;
#  2. the same with the random-walk stand-in (filter.bias_model: random_walk):
#     a lower attitude share, by at least 15 points (the finding of issue 17:
#     the stand-in's kernel under-covers the bias history);
#  3. honest/tactical_consider.yaml: the tactical preset, 15 + 6 Gauss-Markov
#     states considering scale factors, cross-couplings and g-sensitivity: exit 0;
#  4. the same without the consider list: exit 1, attitude overconfident.
# usage: honest_models.sh NAVMC_BINARY HONEST_DIR
set -u
NAVMC="$1"
DIR="$2"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail=0

run() {  # run NAME ARGS...: output in $WORK/NAME.out, status in $rc
  name="$1"; shift
  "$NAVMC" run "$@" -o "$WORK/$name.h5" --quiet --check >"$WORK/$name.out" 2>&1
  rc=$?
}
status() {  # status NAME EXPECTED
  if [ "$rc" -ne "$2" ]; then
    echo "FAIL $1: exit status $rc, expected $2:"; cat "$WORK/$1.out"; fail=1
  else
    echo "ok   $1: exit status $rc"
  fi
  grep -E "(PASS|FAIL)  (nees|mean_nis)" "$WORK/$1.out" | sed 's/^/       /'
}
share() {  # share NAME: the attitude ANEES share inside, in percent (integer part)
  sed -n 's/.*nees attitude: \([0-9]*\)\.[0-9]*% of.*/\1/p' "$WORK/$1.out" | head -n 1
}

run gm "$DIR/gm_matched.yaml"
status gm 0
run gm_rw "$DIR/gm_matched.yaml" --set filter.bias_model=random_walk
gm=$(share gm); rw=$(share gm_rw)
if [ -z "$gm" ] || [ -z "$rw" ] || [ "$rw" -gt $((gm - 15)) ]; then
  echo "FAIL random-walk stand-in: attitude share ${rw:-?}% against ${gm:-?}% with Gauss-Markov states (expected at least 15 points lower)"
  fail=1
else
  echo "ok   random-walk stand-in: attitude share ${rw}% against ${gm}% with Gauss-Markov states"
fi

run consider "$DIR/tactical_consider.yaml"
status consider 0
run no_consider "$DIR/tactical_consider.yaml" --set "filter.consider=[]"
status no_consider 1
if ! grep -Eq "FAIL  nees attitude: " "$WORK/no_consider.out"; then
  echo "FAIL no_consider: the attitude ANEES check did not fail"; fail=1
fi
exit $fail
