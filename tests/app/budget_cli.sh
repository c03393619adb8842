#!/bin/sh
# navmc budget and the covariance sweep from the command line, as a user runs
# them: the documented HDF5 layout and CSV, the summary, the plots, and bad
# input (exit 2, one line naming the key, nothing written); and the numbers:
# matched true = filter sigma, the sources adding up to the total (HDF5 and
# CSV), the summary against the CSV, a sweep point against the budget.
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

PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
# Numbers. Each python check prints what it measured and exits 1 if the
# assertion fails (NaN fails every comparison).
# budget_matched.yaml is matched (every truth term is a filter state with the
# truth's model), so the true sigma equals the filter's own (docs: to 1e-9;
# measured 7e-10): a mismatch between the two propagations, or one source
# left out of the truth model, shows here.
check "matched: true sigma = filter sigma (position, velocity, attitude) to 1e-6 relative" \
  "$PY" - "$W/b.h5" <<'PYEOF'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
r = max(float(np.max(np.abs(f["covariance/%s/true" % q][...] / f["covariance/%s/filter" % q][...] - 1)))
        for q in ("position_ned", "velocity_ned", "attitude_ned"))
print("    largest |true/filter - 1| = %.3g" % r)
sys.exit(not r < 1e-6)
PYEOF
# The sources add up (the gains are the filter's, so the system is linear in
# them): summed over /budget/<q>/<source>, every epoch and axis, they give
# /covariance/<q>/true squared (docs: 1e-9; measured 1e-12). A source counted
# twice or dropped moves the sum by its share.
check "HDF5: sum of the 18 per-source variances = true sigma^2 to 1e-6 relative, every epoch" \
  "$PY" - "$W/b.h5" <<'PYEOF'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
worst = 0.0
for q in ("position_ned", "velocity_ned", "attitude_ned"):
    g = f["budget/" + q]
    src = [str(x) for x in g.attrs["sources"]]
    assert sorted(src) == sorted(g.keys()) and len(src) == 18, (q, src)
    tot = sum(g[k][...] for k in src)
    worst = max(worst, float(np.max(np.abs(tot / f["covariance/%s/true" % q][...] ** 2 - 1))))
print("    largest |sum/true^2 - 1| = %.3g" % worst)
sys.exit(not worst < 1e-6)
PYEOF
# The CSV (final epoch): per quantity and component the source shares sum to
# 100 % +- 0.01 (printed to 4 decimals, 18 sources: rounding <= 0.001), the
# source variances to the total row (9 digits printed: 1e-6), the horizontal
# total is N + E, and the N/E/D totals are the HDF5 file's last true sigma^2.
check "CSV: shares sum to 100 +- 0.01, variances to the total, totals = HDF5 at the final epoch" \
  "$PY" - "$W/b.h5" "$W/b.csv" <<'PYEOF'
import sys, csv, h5py, collections
f = h5py.File(sys.argv[1], "r")
share = collections.defaultdict(float); var = collections.defaultdict(float); tot = {}
for r in csv.DictReader(open(sys.argv[2])):
    k = (r["quantity"], r["component"])
    if r["source"] == "total":
        tot[k] = float(r["variance"])
    else:
        share[k] += float(r["share_percent"]); var[k] += float(r["variance"])
ds = max(abs(share[k] - 100) for k in tot)
dv = max(abs(var[k] / tot[k] - 1) for k in tot)
tp = f["covariance/position_ned/true"][-1] ** 2
dh = abs(tot[("position_ned", "horizontal")] / (tot[("position_ned", "N")] + tot[("position_ned", "E")]) - 1)
dt = max(abs(tot[("position_ned", c)] / tp[i] - 1) for i, c in enumerate("NED"))
print("    %d totals; largest |shares - 100| = %.2g, |sum/total - 1| = %.2g, horizontal/(N+E) - 1 = %.2g, CSV/HDF5 - 1 = %.2g"
      % (len(tot), ds, dv, dh, dt))
sys.exit(not (len(tot) >= 40 and ds <= 0.01 and dv < 1e-6 and dh < 1e-6 and dt < 1e-6))
PYEOF
# The summary's "horizontal, final" line against the CSV: the epoch is the
# 4 min duration, the true and filter sigma are sqrt(horizontal total) to the
# 4 digits printed, true/filter is 1.000 (matched), and the first source's
# share is the CSV's to 0.05 %.
check "summary horizontal, final: 240 s, sigmas and first share = CSV, ratio 1.000" \
  "$PY" - "$W/out" "$W/b.csv" <<'PYEOF'
import sys, csv, re
lines = open(sys.argv[1]).read().splitlines()
i = next(n for n, l in enumerate(lines) if "horizontal, final" in l)
w = lines[i].split()
at, true, filt, ratio = w[2], float(w[4]), float(w[5]), w[6]
src, pct = re.match(r"\s*(\S+) ([0-9.]+)%", lines[i + 1]).groups()
rows = {r["source"]: r for r in csv.DictReader(open(sys.argv[2]))
        if r["quantity"] == "position_ned" and r["component"] == "horizontal"}
ht = float(rows["total"]["variance"]) ** 0.5
print("    printed %s s, %g / %g m (CSV %.5g m), ratio %s, %s %s%% (CSV %s)"
      % (at, true, filt, ht, ratio, src, pct, rows[src]["share_percent"]))
sys.exit(not (at == "240" and abs(true / ht - 1) < 5e-4 and abs(filt / ht - 1) < 5e-4 and ratio == "1.000"
              and abs(float(pct) - float(rows[src]["share_percent"])) <= 0.05))
PYEOF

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

# A least-squares receiver (issue 30): the per-satellite sources.
"$NAVMC" budget "$SRC/scenarios/trade-elevation-mask.yaml" --set "duration=2 min" -o "$W/ls.h5" >"$W/lsout" 2>"$W/lserr"
check "budget of a least-squares receiver exits 0" [ $? -eq 0 ]
check "it names the ranging sources, not the fix noise" \
  sh -c "h5ls '$W/ls.h5/budget/position_ned' | grep -q 'gnss.ionosphere' && grep -q 'gnss.ionosphere' '$W/lsout' && ! h5ls '$W/ls.h5/budget/position_ned' | grep -q 'gnss.position_noise'"
# Tight coupling (issue 30, item 2): the same ranging sources through the
# filter's rows, and the receiver clock as a source of its own.
"$NAVMC" budget "$SRC/scenarios/mismatch/urban-canyon.yaml" --set "duration=50 s" -o "$W/tc.h5" >"$W/tcout" 2>"$W/err"
check "budget of a tightly coupled filter exits 0" [ $? -eq 0 ]
check "it names the ranging sources and the receiver clock" \
  sh -c "h5ls '$W/tc.h5/budget/position_ned' | grep -q 'gnss.multipath' && h5ls '$W/tc.h5/budget/position_ned' | grep -q 'gnss.receiver_clock' && grep -q '23-state filter' '$W/tcout'"

"$NAVMC" sweep "$S" --method covariance --vary "imu.gyro.bias_instability.sigma=1 deg/h,3 deg/h,10 deg/h" \
  --target "max_outage_horizontal_error=5 m" -o "$W/s.h5" >"$W/sout" 2>"$W/serr"
check "covariance sweep exits 0" [ $? -eq 0 ]
check "covariance sweep table has the dominant source" sh -c "head -n 1 '$W/s.csv' | grep -q dominant_source"
check "covariance sweep points are budgets" sh -c "h5ls '$W/s.h5/points/000/budget/position_ned' >/dev/null 2>&1"
# Point 1 (3 deg/h) is budget_matched.yaml itself, so its table value of
# max_outage_horizontal_error is the largest sqrt(true^2 + mean^2) (N + E) in
# b.h5 inside the outage [100 s, 130 s] (3.547 m; to 1e-6 relative), and the
# error grows with the gyro bias instability (1 < 3 < 10 deg/h: 3.34, 3.55,
# 4.63 m): a sweep that did not apply --vary gives three equal values.
check "covariance sweep: point 1 = b.h5's outage maximum to 1e-6, rising with the bias instability" \
  "$PY" - "$W/b.h5" "$W/s.csv" <<'PYEOF'
import sys, csv, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
t = f["time"][...]; s = f["covariance/position_ned/true"][...]; m = f["covariance/position_ned/mean"][...]
a, b = f["outages"][0]
h = np.sqrt(s[:, 0] ** 2 + s[:, 1] ** 2 + m[:, 0] ** 2 + m[:, 1] ** 2)
ref = float(np.max(h[(t >= a) & (t <= b)]))
col = [float(r["max_outage_horizontal_error"]) for r in csv.DictReader(open(sys.argv[2]))]
print("    table %s m; b.h5 outage maximum %.7g m" % (", ".join("%.7g" % c for c in col), ref))
sys.exit(not (len(col) == 3 and abs(col[1] / ref - 1) < 1e-6 and col[0] < col[1] < col[2]))
PYEOF
"$NAVMC" sweep "$S" --method montecarlo --vary "imu.gyro.noise=0.1 deg/sqrt(h)" -o "$W/t.h5" >/dev/null 2>"$W/err"
rc=$?
check "--method typo: exit 2, one line" sh -c "[ $rc -eq 2 ] && [ \$(wc -l <'$W/err') -eq 1 ] && grep -q 'method' '$W/err'"

"$NAVMC" plot "$W/b.h5" -o "$W/plots" >"$W/pout" 2>&1
check "navmc plot draws the stacked budget and the bars" [ -s "$W/plots/budget_time.png" -a -s "$W/plots/budget_bars.png" ]
# The panels' scale (issue 30): a prior variance 1e4 times the rest of the run
# for its first 10 of 600 s is clipped and named, and the rest of the run
# fills the panel (the limit within 1.2x of its largest later value); an
# outage's growth in mid-run (1e4 times the rest) is never clipped.
check "budget panels: the initial transient is clipped, an outage is not" \
  "$PY" - "$SRC/analysis/plot" <<'PYEOF'
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from navmc_plot import budget_ylim
t = np.linspace(0.0, 600.0, 601)
run = 1e-4 * (1.0 + 0.5 * np.sin(t / 50.0))
spike = np.where(t < 10.0, 1.0, run)
outage = run + np.where((t > 200.0) & (t < 320.0), 1.0, 0.0)
top, peak = budget_ylim([spike, 0.8 * run])
top2, peak2 = budget_ylim([outage])
print("    transient: top %.3g, peak %s; outage: top %.3g, peak %s" % (top, peak, top2, peak2))
sys.exit(not (peak == 1.0 and run.max() <= top <= 1.2 * run.max() and peak2 is None and top2 >= outage.max()))
PYEOF

[ $fail -eq 0 ] && echo "budget_cli: all passed"
exit $fail
