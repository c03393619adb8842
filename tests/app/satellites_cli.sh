#!/bin/sh
# GNSS satellites from the command line, as a user runs them (issue 19): the
# urban-canyon scenario (tight coupling) writes /gnss and the summary prints
# its geometry; `navmc plot` draws the satellite count, DOP and sky plot; the
# coupling trade study sweeps mask x integration, and where the receiver has
# no fix (45 deg mask: below 4 satellites) the tight filter, still updating
# with the satellites it has, ends with a smaller error than the loose one,
# which coasts.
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

"$NAVMC" run "$SRC/scenarios/urban-canyon.yaml" --trials 4 --set "duration=2 min" -o "$W/u.h5" >"$W/out" 2>"$W/err"
check "urban-canyon run exits 0" [ $? -eq 0 ]
check "summary prints the fewest visible satellites" grep -q "fewest visible satellites" "$W/out"
check "summary prints the largest PDOP" grep -q "largest PDOP" "$W/out"
for d in time satellites dop satellite_ids azimuth elevation; do
  check "/gnss/$d written" sh -c "h5ls '$W/u.h5/gnss' | grep -q '^$d '"
done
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
exit $fail
