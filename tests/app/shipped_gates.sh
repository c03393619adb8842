#!/bin/sh
# Every shipped scenario that is run (issue 31) passes its own gate: navmc run
# S --check, the scenario's trial count and seed, exits 0. The top-level
# scenarios are honest filters (the default gate or their own checks:); each
# scenario in scenarios/mismatch/ is a named demonstration whose checks:
# block asserts the lie its header documents, so it passes exactly when that
# lie is seen, and navmc check's first warning names the budget's top cause.
# The trade studies' base points are run too (navmc run runs the scenario
# without its sweep); a covariance twin (*-covariance.yaml) runs the same base
# as the study it includes, so it is left out.
# usage: shipped_gates.sh NAVMC_BINARY SCENARIO_DIR
set -u
NAVMC="$1"
DIR="$2"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail=0
n=0
for f in "$DIR"/*.yaml "$DIR"/mismatch/*.yaml; do
  s=$(basename "$f" .yaml)
  case "$s" in *-covariance) continue ;; esac
  n=$((n + 1))
  "$NAVMC" run "$f" --check --quiet -o "$WORK/$s.h5" >"$WORK/$s.out" 2>&1
  rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "FAIL $f: navmc run --check exit $rc:"; cat "$WORK/$s.out"; fail=1
  else
    echo "ok   $f: $(grep -c PASS "$WORK/$s.out") checks passed"
  fi
done
# the mismatch directory is not empty and each of its files declares its checks
[ "$n" -ge 12 ] || { echo "FAIL only $n scenarios"; fail=1; }
for f in "$DIR"/mismatch/*.yaml; do
  grep -q '^checks:' "$f" || { echo "FAIL $f: a named mismatch without a checks: block"; fail=1; }
  # The lint names the budget's top cause (issue 31, item 5): navmc check's
  # first warning is about the term its budget line finds the largest source
  # of the worst true/filter ratio, and the file's header names that term.
  s=$(basename "$f" .yaml)
  "$NAVMC" check "$f" >"$WORK/$s.check" 2>"$WORK/$s.lint"
  src=$(sed -n 's/^# budget: .* largest source \([^ ]*\) .*/\1/p' "$WORK/$s.check")
  first=$(sed -n '1s/^navmc: warning: \([^:]*\):.*/\1/p' "$WORK/$s.lint")
  if [ -n "$src" ] && [ "$src" = "$first" ] && grep -q "^#.*$src" "$f"; then
    echo "ok   $f: lint first names the budget's top cause $src"
  else
    echo "FAIL $f: budget's top cause '$src', first warning '$first' (and the header must name it)"; fail=1
  fi
done
exit $fail
