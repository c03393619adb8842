#!/bin/sh
# Pass rate of flaky-prone tests: runs the ctest tests matching REGEX, N times
# over, in BUILD_DIR, and prints per test how many runs passed, with the
# slowest run. Used for the MPI stop and hang modes (docs/TESTING.md).
#   usage: tools/repeat_tests.sh BUILD_DIR REGEX N
set -eu
BUILD_DIR="$1"; REGEX="$2"; N="$3"
LOG="$(mktemp)"
trap 'rm -f "$LOG"' EXIT
i=0
while [ "$i" -lt "$N" ]; do
  i=$((i + 1))
  ctest --test-dir "$BUILD_DIR" -R "$REGEX" --output-on-failure >"$LOG.run" 2>&1 || true
  # "  1/9 Test #4: mpi_kill .......   Passed   12.31 sec"
  sed -n 's/^ *[0-9]*\/[0-9]* Test *#[0-9]*: \([^ ]*\) [ .*]*\([A-Za-z*][A-Za-z* ]*[a-z]\) *\([0-9.]*\) sec$/\1 \2 \3/p' "$LOG.run" >>"$LOG"
  grep -q "tests passed" "$LOG.run" || cat "$LOG.run" >&2
done
rm -f "$LOG.run"
awk -v n="$N" '{ t = $1; runs[t]++; if ($2 == "Passed") ok[t]++; if ($NF > slow[t]) slow[t] = $NF }
  END { for (t in runs) printf "%-24s %d of %d passed (of %d runs), slowest %.1f s\n", t, ok[t] + 0, n, runs[t], slow[t] }' "$LOG" | sort
