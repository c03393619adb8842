#!/bin/sh
# Interleaved timing of two navmc builds (a refactor must stay within noise):
#   tools/bench_ab.sh OLD_NAVMC NEW_NAVMC [ROUNDS]
# Runs `navmc bench` (15, 21 and 33 states at covariance_interval 20, 1 and 2
# threads, no memory runs) alternately with each binary, ROUNDS times (default
# 4), so that a change in the machine's load hits both alike, and prints the
# ns per trial-epoch per core of every round, then each binary's median.
set -eu
old="$1"; new="$2"; rounds="${3:-4}"
dir=$(mktemp -d)
i=1
while [ "$i" -le "$rounds" ]; do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    "$bin" bench --states biases scale_factors cross_couplings --interval 20 --no-rss \
      -o "$dir/$which-$i.csv" >/dev/null
  done
  i=$((i + 1))
done
/usr/bin/python3 - "$dir" "$rounds" <<'PY'
import csv, glob, statistics, sys
d, rounds = sys.argv[1], int(sys.argv[2])
rows = {}
for which in ("old", "new"):
    for i in range(1, rounds + 1):
        for r in csv.DictReader(open(f"{d}/{which}-{i}.csv")):
            if r["metric"] != "ns_per_trial_epoch_per_core":
                continue
            rows.setdefault((r["states"], r["threads"]), {}).setdefault(which, []).append(float(r["value"]))
print(f"{'states':>16} {'threads':>7}  {'old ns (rounds)':<40} {'new ns (rounds)':<40} median new/old")
for (st, th), v in sorted(rows.items()):
    o, n = v.get("old", []), v.get("new", [])
    ratio = statistics.median(n) / statistics.median(o)
    print(f"{st:>16} {th:>7}  {' '.join(f'{x:.0f}' for x in o):<40} {' '.join(f'{x:.0f}' for x in n):<40} {ratio:.3f}")
PY
