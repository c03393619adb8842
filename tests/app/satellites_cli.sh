#!/bin/sh
# GNSS satellites from the command line, as a user runs them (issue 19): the
# urban-canyon scenario (tight coupling) writes /gnss and the summary prints
# its geometry; `navmc plot` draws the satellite count, DOP and sky plot; the
# coupling trade study sweeps mask x integration, and where the receiver has
# no fix (45 deg mask: below 4 satellites) the tight filter, still updating
# with the satellites it has, ends with a smaller error than the loose one,
# which coasts. /gnss is checked against its own geometry (counts, mask, DOP
# recomputed), an open-sky twin, and loose = tight where there is a fix.
# usage: satellites_cli.sh NAVMC_BINARY SOURCE_DIR
set -u
NAVMC="$1"
SRC="$2"
W="$(mktemp -d)"
trap 'rm -rf "$W"' EXIT
fail=0
check() {  # description, then a command that must succeed
  d="$1"; shift
  if "$@"; then echo "ok   $d"; else echo "FAIL $d"; fail=1; fi
}

"$NAVMC" run "$SRC/scenarios/mismatch/urban-canyon.yaml" --trials 4 --set "duration=2 min" -o "$W/u.h5" >"$W/out" 2>"$W/err"
check "urban-canyon run exits 0" [ $? -eq 0 ]
check "summary prints the fewest visible satellites" grep -q "fewest visible satellites" "$W/out"
check "summary prints the largest PDOP" grep -q "largest PDOP" "$W/out"
for d in time satellites dop satellite_ids azimuth elevation; do
  check "/gnss/$d written" sh -c "h5ls '$W/u.h5/gnss' | grep -q '^$d '"
done
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
# Numbers. Each python check prints what it measured and exits 1 if the
# assertion fails (NaN fails every comparison).
# /gnss against itself and the summary, recomputed from the geometry: per
# epoch the satellite count is the number of finite elevations, every one
# at or above the 10 deg mask; the minimum is the attribute min_satellites
# and the summary's "fewest visible satellites"; and where 4 or more are
# visible, PDOP/HDOP/VDOP recomputed from azimuth and elevation
# (sqrt of the trace of (H^T H)^-1, H = [-los_NED, 1]) equal /gnss/dop to
# 1e-6 relative: a wrong elevation, a satellite dropped from the DOP, or the
# DOP columns out of order shows. The largest PDOP (attribute max_pdop and
# the summary, to its 4 digits) is the largest of /gnss/dop, or inf where
# some epoch has fewer than 4 (no fix).
sky_check='
import sys, re, h5py, numpy as np
f = h5py.File(sys.argv[1], "r"); g = f["gnss"]
n = g["satellites"][...]; el = g["elevation"][...]; az = g["azimuth"][...]; dop = g["dop"][...]
vis = np.isfinite(el)
ok_count = bool(np.all(vis.sum(axis=1) == n)) and float(np.nanmin(el)) >= np.radians(10) - 1e-12
fewest = int(re.search(r"fewest visible satellites\s+(\d+)", open(sys.argv[2]).read()).group(1))
largest = float(re.search(r"largest PDOP\s+(\S+)", open(sys.argv[2]).read()).group(1))
pmax = float("inf") if np.any(n < 4) else float(np.max(dop[:, 1]))
ok_pdop = (pmax == g.attrs["max_pdop"] == largest) if np.isinf(pmax) else \
    (abs(g.attrs["max_pdop"] / pmax - 1) < 1e-12 and abs(largest / pmax - 1) < 5e-4)
worst = 0.0; m = 0
for k in np.flatnonzero(n >= 4):
    e = el[k, vis[k]]; a = az[k, vis[k]]
    H = np.column_stack([-np.cos(e) * np.cos(a), -np.cos(e) * np.sin(a), np.sin(e), np.ones(len(e))])
    Q = np.linalg.inv(H.T @ H)
    mine = np.sqrt([Q[0, 0] + Q[1, 1] + Q[2, 2], Q[0, 0] + Q[1, 1], Q[2, 2]])
    worst = max(worst, float(np.max(np.abs(mine / dop[k, 1:4] - 1)))); m += 1
print("    %d epochs, %d .. %d satellites (attribute %d, summary %d), counts = finite elevations >= mask: %s; "
      "DOP recomputed at %d epochs, largest relative difference %.2g; max PDOP %.5g (attribute %.5g, summary %g)"
      % (len(n), n.min(), n.max(), g.attrs["min_satellites"], fewest, ok_count, m, worst, pmax, g.attrs["max_pdop"],
         largest))
sys.exit(not (ok_count and ok_pdop and n.min() == g.attrs["min_satellites"] == fewest and n.max() <= 12
              and (m == 0 or worst < 1e-6) and bool(np.all(np.isnan(dop[n < 4])))))
'
check "urban canyon /gnss: counts = finite elevations >= 10 deg, min = attribute = summary, DOP from az/el" \
  "$PY" -c "$sky_check" "$W/u.h5" "$W/out"
# The same 2 min without the walls (building height 0; the geometry does not
# depend on the trial, so 1 trial): Groves' nominal 30 satellites above 10 deg
# at 48 deg N give 4 to 12 at every epoch (measured 10). The walls only take
# satellites away: at every epoch the canyon's visible set is a subset of the
# open sky's, with the same elevations, and on average at most half as many
# (a 20 m street between 25 m walls blocks below atan(25 / 10) = 68 deg
# across the street; measured 2.1 against 10).
"$NAVMC" run "$SRC/scenarios/mismatch/urban-canyon.yaml" --trials 1 --set "duration=2 min" \
  --set gnss.urban_canyon.building_height=0m -o "$W/o.h5" >"$W/oout" 2>"$W/oerr"
check "open-sky run exits 0" [ $? -eq 0 ]
check "open sky /gnss: the same checks, 4 to 12 satellites" "$PY" -c "$sky_check" "$W/o.h5" "$W/oout"
check "canyon's satellites a subset of the open sky's at every epoch, mean count below half" \
  "$PY" - "$W/u.h5" "$W/o.h5" <<'PYEOF'
import sys, h5py, numpy as np
u = h5py.File(sys.argv[1], "r")["gnss"]; o = h5py.File(sys.argv[2], "r")["gnss"]
same = u["time"].shape == o["time"].shape and bool(np.all(u["time"][...] == o["time"][...])) \
    and bool(np.all(u["satellite_ids"][...] == o["satellite_ids"][...]))
eu = u["elevation"][...]; eo = o["elevation"][...]
vu = np.isfinite(eu)
subset = same and bool(np.all(np.isfinite(eo)[vu])) and bool(np.all(eu[vu] == eo[vu]))
nu = float(np.mean(u["satellites"][...])); no = float(np.mean(o["satellites"][...]))
print("    mean satellites %.3g canyon, %.3g open sky (ratio %.3g, min open %d); subset with equal elevations: %s"
      % (nu, no, nu / no, o["satellites"][...].min(), subset))
sys.exit(not (subset and nu < 0.5 * no and o["satellites"][...].min() >= 4))
PYEOF
"$NAVMC" plot "$W/u.h5" -o "$W/fig" >"$W/pout" 2>"$W/perr"
check "plot exits 0" [ $? -eq 0 ]
check "gnss_dop.png drawn" [ -s "$W/fig/gnss_dop.png" ]
check "gnss_sky.png drawn" [ -s "$W/fig/gnss_sky.png" ]

"$NAVMC" sweep "$SRC/scenarios/trade-coupling.yaml" --set trials=4 --set "duration=2 min" -o "$W/t.h5" \
  >"$W/sout" 2>"$W/serr"
check "trade-coupling sweep exits 0" [ $? -eq 0 ]
check "trade-coupling table has 12 points" sh -c "[ \$(tail -n +2 '$W/t.csv' | wc -l) -eq 12 ]"
# columns: point, mask [rad], integration, final_horizontal_error, ...; 45 deg = 0.785 rad
loose=$(awk -F, '$3 == "loosely_coupled" && $2 > 0.78 {print $4}' "$W/t.csv")
tight=$(awk -F, '$3 == "tightly_coupled" && $2 > 0.78 {print $4}' "$W/t.csv")
check "45 deg mask: tight ($tight m) below loose ($loose m)" awk -v a="$tight" -v b="$loose" 'BEGIN {exit !(a < b)}'
# Where the receiver always has a fix (masks 10 to 35 deg: 4 or more
# satellites) the loose and the tight filter use the same ranges and agree
# (docs/GNSS.md: 3.24 / 3.24 m at 10 deg ... 6.31 / 6.31 m at 35 deg): their
# time-RMS horizontal errors within 3 % (measured up to 0.3 %) at each of the
# four masks. A tight update with wrong noise, sign or lever arm breaks it.
check "masks 10 .. 35 deg: tight and loose time-RMS horizontal error within 3 %" \
  "$PY" - "$W/t.csv" <<'PYEOF'
import sys, csv, collections
e = collections.defaultdict(dict)
for r in csv.DictReader(open(sys.argv[1])):
    e[round(float(r["gnss.elevation_mask"]), 6)][r["filter.integration"]] = float(r["rms_horizontal_error"])
masks = sorted(m for m in e if m < 0.62)      # 35 deg = 0.611 rad
d = [abs(e[m]["tightly_coupled"] / e[m]["loosely_coupled"] - 1) for m in masks]
print("    %s" % ", ".join("%.0f deg %.4g / %.4g m" % (m * 57.29578, e[m]["loosely_coupled"], e[m]["tightly_coupled"])
                          for m in masks))
sys.exit(not (len(masks) == 4 and max(d) < 0.03))
PYEOF
exit $fail
