#!/bin/sh
# Peak resident memory of `navmc run` against trial count: the default scenario
# shortened to one minute (its 60 s outage moved to 30-40 s, inside the run),
# 1,000 and 10,000 trials (override with arguments),
# each under /usr/bin/time -v. Memory is flat when the peaks differ by a few MB.
#   usage: tools/memory.sh [TRIALS...]     env: NAVMC (binary), MEMORY_THREADS
set -eu
cd "$(dirname "$0")/.."
NAVMC="${NAVMC:-./build/app/navmc}"
[ -x "$NAVMC" ] || { echo "memory: $NAVMC not built (run tools/build.sh)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "memory: /usr/bin/time missing (apt-get install time)" >&2; exit 2; }
[ $# -gt 0 ] || set -- 1000 10000
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
printf '%10s %14s %10s %12s\n' trials "peak RSS [MB]" "wall [s]" "trials/s"
first=""
for n in "$@"; do
  /usr/bin/time -v "$NAVMC" run scenarios/default.yaml --trials "$n" --set duration=1min \
    --set 'gnss.outages=[{start: 30 s, duration: 10 s}]' \
    ${MEMORY_THREADS:+--threads "$MEMORY_THREADS"} -o "$WORK/run-$n.h5" --force --quiet 2>"$WORK/time-$n.txt" ||
    { echo "memory: navmc run --trials $n failed:" >&2; cat "$WORK/time-$n.txt" >&2; exit 1; }
  kb="$(sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$WORK/time-$n.txt")"
  wall="$(sed -n 's/^[[:space:]]*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$WORK/time-$n.txt" |
          awk -F: '{ s = 0; for (i = 1; i <= NF; i++) s = 60 * s + $i; print s }')"
  awk -v n="$n" -v kb="$kb" -v w="$wall" 'BEGIN { printf "%10d %14.1f %10.1f %12.0f\n", n, kb / 1024, w, (w > 0 ? n / w : 0) }'
  [ -n "$first" ] || first="$kb"
  last="$kb"
done
awk -v a="$first" -v b="$last" 'BEGIN { printf "peak RSS growth from first to last: %+.1f MB\n", (b - a) / 1024 }'
