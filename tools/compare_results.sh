#!/bin/sh
# Bitwise comparison of two navmc builds (refactors must not change a bit):
#   tools/compare_results.sh OLD_NAVMC NEW_NAVMC [OUT_DIR]
# Runs every shipped scenario and every test scenario with each binary, at 1
# and 2 threads (`navmc run`; `navmc sweep` for files with a sweep: block), and
# compares the result files dataset by dataset and attribute by attribute with
# tests/mpi/compare_h5.py (which ignores only `created`, `run_time` and
# `trials_per_second`). Prints one line per comparison; exits 1 on any difference.
# Scenarios made to diverge, run long or fail a gate still write results and are compared.
set -u
cd "$(dirname "$0")/.."
old="$1"; new="$2"; out="${3:-$(mktemp -d)}"
py=/usr/bin/python3
mkdir -p "$out"
fail=0; n=0
for f in scenarios/*.yaml tests/app/data/*.yaml tests/app/checks/declared.yaml tests/app/checks/matched.yaml \
         tests/mpi/run.yaml tests/mpi/sweep.yaml tests/reliability/diverge.yaml tests/reliability/small.yaml; do
  base=$(basename "$f" .yaml)
  if grep -q '^sweep:' "$f"; then cmd=sweep; else cmd=run; fi
  for t in 1 2; do
    for which in old new; do
      bin=$old; [ "$which" = new ] && bin=$new
      "$bin" $cmd "$f" -o "$out/$base-$t-$which.h5" --threads "$t" --force --quiet >"$out/$base-$t-$which.log" 2>&1
      echo $? >"$out/$base-$t-$which.rc"
    done
    n=$((n + 1))
    rco=$(cat "$out/$base-$t-old.rc"); rcn=$(cat "$out/$base-$t-new.rc")
    if [ "$rco" != "$rcn" ]; then
      echo "DIFF $f threads $t: exit status $rco vs $rcn"; fail=1; continue
    fi
    if [ ! -f "$out/$base-$t-old.h5" ]; then
      echo "same $f threads $t: exit $rco, no result file from either"; continue
    fi
    if msg=$("$py" tests/mpi/compare_h5.py "$out/$base-$t-old.h5" "$out/$base-$t-new.h5"); then
      echo "same $f ($cmd) threads $t: exit $rco, $msg"
    else
      echo "DIFF $f ($cmd) threads $t: $msg"; fail=1
    fi
  done
done
echo "compare_results: $n comparisons, $( [ $fail = 0 ] && echo 'all bitwise identical' || echo 'DIFFERENCES' )"
exit $fail
