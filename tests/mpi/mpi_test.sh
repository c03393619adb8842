#!/bin/sh
# tests/mpi: navmc under mpirun (built with -DNAVMC_MPI=ON).
#   usage: mpi_test.sh MODE NAVMC MPIEXEC [REFERENCE_NAVMC]
#   MODE   run    -np 2 and -np 3 give a file identical to the single-process run
#          sweep  the same for a sweep (every point, the table and the CSV)
#          kill   SIGKILL to rank 1 mid-run    } non-zero exit; the finished trials written, marked
#          interrupt  SIGINT to mpirun mid-run } incomplete, equal to a single-process run over them;
#          term   SIGTERM to every rank        } no temporary file; the stop latency, bounded
#          hang   rank 1 stops responding: declared lost within --rank-timeout, exit 3, trials kept
#          sweep_covariance  a 12-point covariance sweep over 2 and 3 ranks equals one process
#          sweep_resume  the Slurm script of docs/CLUSTER.md: SIGTERM keeps finished points, run again on 3 ranks it completes
#          bad    bad input under mpirun: exit 2 and one error line (not one per rank)
#   REFERENCE_NAVMC: the single-process binary (default: NAVMC itself, run without mpirun)
# "Identical" is compare_h5.py: every dataset and attribute bit for bit, except
# the time stamp and run-time attributes.
set -eu
MODE="$1"
NAVMC="$2"
MPIEXEC="$3"
REF="${4:-$2}"
HERE="$(cd "$(dirname "$0")" && pwd)"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
# CI runs as root; containers often forbid the cross-memory attach of Open MPI's
# shared-memory transport, hence single_copy_mechanism none.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
MPIRUN="$MPIEXEC --oversubscribe"
fail() { echo "FAIL: $*" >&2; exit 1; }
# Debian's Python has h5py (python3-h5py, installed by tools/setup.sh); prefer it
# to a python3 earlier on PATH, as `navmc plot` does.
PY=python3
/usr/bin/python3 -c 'import h5py' 2>/dev/null && PY=/usr/bin/python3

# The ranks of this job: their environment names the rank, their command line our directory.
rank_pid() {
  for d in /proc/[0-9]*; do
    grep -qa "$WORK" "$d/cmdline" 2>/dev/null || continue
    tr '\0' '\n' <"$d/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$1" || continue
    echo "${d#/proc/}"
  done
}
# Waits until rank 0 has its temporary file and has written trials into it.
wait_for_trials() {
  i=0
  while :; do
    tmp="$(ls "$WORK/out" | grep '^long\.h5\.tmp\.' || true)"
    [ -n "$tmp" ] && [ "$(stat -c %s "$WORK/out/$tmp" 2>/dev/null || echo 0)" -gt 100000 ] && break
    i=$((i + 1))
    [ $i -lt 600 ] || { kill "$JOB" 2>/dev/null; fail "no trials written after 60 s"; }
    sleep 0.1
  done
}
# The points in a sweep file (0 if it is not there yet).
points_in() {
  $PY -c 'import h5py, sys
try:
    print(len(h5py.File(sys.argv[1], "r")["points"]))
except Exception:
    print(0)' "$1"
}
# check_kept OUT [any]: the stopped run wrote OUT (marked incomplete unless
# `any`) and nothing else, and its statistics equal those of a single-process
# run over the same trials, dataset by dataset. Sets $kept.
check_kept() {
  [ -e "$1" ] || fail "no output file: the finished trials were lost"
  left="$(ls -A "$(dirname "$1")" | grep -v "^$(basename "$1")\$" || true)"
  [ -z "$left" ] || fail "left behind: $left"
  kept=$($PY -c 'import h5py, sys
f = h5py.File(sys.argv[1], "r")
assert sys.argv[2] == "any" or f.attrs["complete"] == 0, "not marked incomplete"
print(int(f.attrs["trials"]))' "$1" "${2:-}") || fail "$1 is not marked incomplete"
  [ "$kept" -gt 0 ] || fail "no trials kept"
  "$REF" run "$HERE/long.yaml" --trials "$kept" -o "$WORK/same-trials.h5" --quiet --threads 2 ||
    fail "single-process run over the same $kept trials"
  $PY "$HERE/compare_h5.py" "$WORK/same-trials.h5" "$1" --root-attrs-ignored complete,trials_requested,scenario ||
    fail "the $kept kept trials differ from a single-process run over them"
}

case "$MODE" in
run)
  "$REF" run "$HERE/run.yaml" -o "$WORK/ref.h5" --quiet --threads 2 || fail "single-process run"
  # 2 ranks of 1 thread, 3 ranks of 2 threads: other blocks, other owners, same bits.
  $MPIRUN -np 2 "$NAVMC" run "$HERE/run.yaml" -o "$WORK/np2.h5" --threads 1 >/dev/null 2>"$WORK/np2.err" ||
    { cat "$WORK/np2.err" >&2; fail "mpirun -np 2"; }
  grep -q 'trials on 2 ranks' "$WORK/np2.err" || fail "-np 2 did not spread the trials (no 'on 2 ranks' progress)"
  $MPIRUN -np 3 "$NAVMC" run "$HERE/run.yaml" -o "$WORK/np3.h5" --quiet --threads 2 || fail "mpirun -np 3"
  $PY "$HERE/compare_h5.py" "$WORK/ref.h5" "$WORK/np2.h5" || fail "-np 2 differs from the single-process run"
  $PY "$HERE/compare_h5.py" "$WORK/ref.h5" "$WORK/np3.h5" || fail "-np 3 differs from the single-process run"
  ;;
sweep)
  "$REF" sweep "$HERE/sweep.yaml" -o "$WORK/ref.h5" --quiet --threads 2 >/dev/null || fail "single-process sweep"
  for np in 2 3; do
    $MPIRUN -np "$np" "$NAVMC" sweep "$HERE/sweep.yaml" -o "$WORK/np$np.h5" --quiet --threads 1 >/dev/null ||
      fail "mpirun -np $np sweep"
    $PY "$HERE/compare_h5.py" "$WORK/ref.h5" "$WORK/np$np.h5" || fail "-np $np sweep differs"
    cmp "$WORK/ref.csv" "$WORK/np$np.csv" || fail "-np $np sweep table (CSV) differs"
    [ ! -e "$WORK/np$np.h5.partial" ] || fail "-np $np left the partial file"
  done
  ;;
kill | interrupt | term)
  # Stops keep finished work (issue 22). kill: SIGKILL to rank 1 (Open MPI then
  # stops the job: SIGCONT, SIGTERM, SIGKILL); interrupt: SIGINT to mpirun
  # (Ctrl-C), which stops the job the same way; term: SIGTERM to every rank at
  # once, as Slurm does at a time limit or scancel. Open MPI waits
  # odls_base_sigkill_timeout between its signals (default 1 s); 10 s here, as
  # docs/CLUSTER.md advises, so that the bound holds on a loaded machine.
  # (term: the ranks get SIGTERM themselves; Open MPI's delays only hold up
  # mpirun's exit afterwards, so its default is kept.)
  export OMPI_MCA_odls_base_sigkill_timeout=10
  [ "$MODE" = term ] && export OMPI_MCA_odls_base_sigkill_timeout=1
  mkdir "$WORK/out"
  OUT="$WORK/out/long.h5"
  timeout 120 $MPIRUN -np 2 "$NAVMC" run "$HERE/long.yaml" -o "$OUT" --threads 1 >"$WORK/stdout" 2>"$WORK/stderr" &
  JOB=$!
  wait_for_trials
  victim="$(rank_pid 1)"
  first="$(rank_pid 0)"
  [ -n "$victim" ] && [ -n "$first" ] || { kill "$JOB" 2>/dev/null; fail "ranks not found"; }
  t0=$(date +%s.%N)
  case "$MODE" in
  kill) kill -KILL "$victim" ;;
  interrupt)
    mpirun_pid="$(ps -o pid= --ppid "$JOB" | tr -d ' ')"  # timeout's child
    [ -n "$mpirun_pid" ] || fail "mpirun not found"
    kill -INT "$mpirun_pid"
    ;;
  term) kill -TERM "$first" "$victim" ;;
  esac
  # The stop latency: from the signal until the file is in place (mpirun
  # itself exits later: after a non-zero exit Open MPI tears the job down with
  # its own delays).
  latency=""
  while kill -0 "$JOB" 2>/dev/null; do
    [ -z "$latency" ] && [ -e "$OUT" ] && latency=$(echo "$(date +%s.%N) - $t0" | bc)
    sleep 0.05
  done
  [ -z "$latency" ] && [ -e "$OUT" ] && latency=$(echo "$(date +%s.%N) - $t0" | bc)
  rc=0
  wait "$JOB" || rc=$?
  cat "$WORK/stderr" >&2
  [ -n "$latency" ] || fail "no output file after the $MODE: the finished trials were lost"
  [ "$rc" -ne 124 ] || fail "the job hung after the $MODE"
  [ "$rc" -ne 0 ] || fail "exit status 0 after the $MODE"
  sleep 1  # rank 0 may outlive mpirun for a moment
  [ -z "$(rank_pid 0)" ] || fail "rank 0 still running"
  check_kept "$OUT"
  # The bound: Open MPI's own delay (10 s before SIGTERM for kill and
  # interrupt, none for term) plus 30 s for navmc to gather and write.
  delay=10
  [ "$MODE" = term ] && delay=0
  [ "$(echo "$latency < $delay + 30" | bc)" -eq 1 ] || fail "stop latency $latency s (bound $delay + 30 s)"
  echo "$MODE (rank 1 pid $victim): exit $rc, $kept of 20000 trials kept, stop latency $latency s (Open MPI's delay: $delay s)"
  ;;
hang)
  # Rank 1 stops responding after one block (NAVMC_TEST_HANG_RANK): it is
  # declared lost after --rank-timeout, rank 0 runs its block, and the run ends
  # with exit 3 and the trials handed out, written.
  mkdir "$WORK/out"
  OUT="$WORK/out/long.h5"
  start=$(date +%s.%N)
  NAVMC_TEST_HANG_RANK=1 timeout 120 $MPIRUN -np 2 -x NAVMC_TEST_HANG_RANK "$NAVMC" run "$HERE/long.yaml" -o "$OUT" \
    --threads 1 --rank-timeout 3s >"$WORK/stdout" 2>"$WORK/stderr" &
  JOB=$!
  seen=""
  while kill -0 "$JOB" 2>/dev/null; do
    if [ -z "$seen" ] && grep -q 'declared lost' "$WORK/stderr"; then seen=$(echo "$(date +%s.%N) - $start" | bc); fi
    sleep 0.1
  done
  rc=0
  wait "$JOB" || rc=$?
  cat "$WORK/stderr" >&2
  [ -n "$seen" ] || seen=$(echo "$(date +%s.%N) - $start" | bc)
  [ "$rc" -eq 3 ] || fail "exit status $rc, expected 3"
  [ "$(grep -c '^navmc: error: ' "$WORK/stderr")" -eq 1 ] || fail "expected one navmc error line"
  grep -q "^navmc: error: MPI rank 1 on $(hostname) sent nothing for [0-9]* s (--rank-timeout 3 s)" "$WORK/stderr" ||
    fail "the lost rank is not named (rank and host)"
  # Reported within the timeout plus start-up and one block, with a wide margin.
  [ "$(echo "$seen < 3 + 40" | bc)" -eq 1 ] || fail "lost rank reported after $seen s"
  check_kept "$OUT" any
  echo "hang: rank 1 reported lost $seen s after the start (timeout 3 s), exit 3, $kept trials kept"
  ;;
sweep_covariance)
  # A covariance sweep spreads its points (not trials) over the ranks.
  S="$HERE/sweep_covariance.yaml"
  t=$(date +%s.%N)
  "$REF" sweep "$S" -o "$WORK/ref.h5" --quiet --threads 1 >/dev/null || fail "single-process sweep"
  echo "1 process: $(echo "$(date +%s.%N) - $t" | bc) s"
  for np in 2 3; do
    t=$(date +%s.%N)
    $MPIRUN -np "$np" "$NAVMC" sweep "$S" -o "$WORK/np$np.h5" --threads 1 >/dev/null 2>"$WORK/np$np.err" ||
      { cat "$WORK/np$np.err" >&2; fail "mpirun -np $np sweep"; }
    echo "$np ranks: $(echo "$(date +%s.%N) - $t" | bc) s"
    grep -q "12 points over $np ranks" "$WORK/np$np.err" || fail "-np $np did not spread the points"
    $PY "$HERE/compare_h5.py" "$WORK/ref.h5" "$WORK/np$np.h5" || fail "-np $np covariance sweep differs"
    cmp "$WORK/ref.csv" "$WORK/np$np.csv" || fail "-np $np sweep table (CSV) differs"
  done
  ;;
sweep_resume)
  # The Slurm batch script of docs/CLUSTER.md (docs/slurm/navmc-sweep.sbatch), run
  # as Slurm would run it: a covariance sweep on 2 ranks gets SIGTERM on every
  # rank (a time limit) and keeps its finished points; the same script again,
  # on 3 ranks, resumes and completes it, equal to one process. The test hook
  # NAVMC_TEST_HOLD_AFTER_POINTS=2 makes rank 0 hand out nothing after two
  # points until the signal, so the sweep cannot finish between the poll and
  # the SIGTERM (issue 38: it did, once all 12 points were quicker than a poll).
  S="$HERE/sweep_covariance.yaml"
  SET="duration=30 min"
  SCRIPT="$HERE/../../docs/slurm/navmc-sweep.sbatch"
  "$REF" sweep "$S" --set "$SET" -o "$WORK/ref.h5" --quiet --threads 1 >/dev/null || fail "single-process sweep"
  mkdir "$WORK/out"
  OUT="$WORK/out/sweep.h5"
  # The ranks get SIGTERM themselves (as from Slurm): Open MPI's delays would
  # only hold up mpirun's exit afterwards, so its default 1 s is used here.
  NAVMC_TEST_HOLD_AFTER_POINTS=2 MPIRUN="$MPIRUN -np 2 -x NAVMC_TEST_HOLD_AFTER_POINTS" NAVMC="$NAVMC" \
    SLURM_CPUS_PER_TASK=1 OMPI_MCA_odls_base_sigkill_timeout=1 \
    timeout 120 sh "$SCRIPT" "$S" "$OUT" --set "$SET" \
    >"$WORK/stdout" 2>"$WORK/stderr" &
  JOB=$!
  i=0
  while [ "$(points_in "$OUT.partial")" -lt 2 ]; do
    i=$((i + 1))
    [ $i -lt 600 ] || { kill "$JOB" 2>/dev/null; fail "no points after 60 s"; }
    kill -0 "$JOB" 2>/dev/null || { cat "$WORK/stderr" >&2; fail "the sweep ended before two points were kept"; }
    sleep 0.1
  done
  r0="$(rank_pid 0)"; r1="$(rank_pid 1)"
  [ -n "$r0" ] && [ -n "$r1" ] || { kill "$JOB" 2>/dev/null; fail "ranks not found (rank 0: '${r0}', rank 1: '${r1}')"; }
  kill -TERM "$r0" "$r1"
  rc=0
  wait "$JOB" || rc=$?
  cat "$WORK/stderr" >&2
  [ "$rc" -ne 0 ] || fail "exit status 0 after SIGTERM"
  [ ! -e "$OUT" ] || fail "the sweep finished before the signal"
  kept=$(points_in "$OUT.partial")
  [ "$kept" -ge 2 ] && [ "$kept" -lt 12 ] || fail "$kept points in the partial file"
  left="$(ls -A "$WORK/out" | grep -v '^sweep\.h5\.partial$' || true)"
  [ -z "$left" ] || fail "left behind: $left"
  MPIRUN="$MPIRUN -np 3" NAVMC="$NAVMC" SLURM_CPUS_PER_TASK=1 sh "$SCRIPT" "$S" "$OUT" --set "$SET" \
    >/dev/null 2>"$WORK/resume.err" || { cat "$WORK/resume.err" >&2; fail "the script again (--resume) on 3 ranks"; }
  grep -q "resuming: $kept of 12 points" "$WORK/resume.err" || fail "--resume did not reuse the $kept points"
  $PY "$HERE/compare_h5.py" "$WORK/ref.h5" "$OUT" || fail "the resumed sweep differs from one process"
  echo "sweep_resume: $kept of 12 points kept after SIGTERM on 2 ranks, completed on 3 ranks, identical"
  ;;
bad)
  rc=0
  $MPIRUN -np 2 "$NAVMC" run "$WORK/missing.yaml" -o "$WORK/x.h5" 2>"$WORK/stderr" || rc=$?
  cat "$WORK/stderr" >&2
  [ "$rc" -eq 2 ] || fail "exit status $rc, expected 2"
  [ "$(grep -c '^navmc: error: ' "$WORK/stderr")" -eq 1 ] || fail "expected exactly one error line"
  [ ! -e "$WORK/x.h5" ] || fail "output written"
  ;;
*)
  fail "unknown mode $MODE"
  ;;
esac
echo "mpi_test $MODE: OK"
