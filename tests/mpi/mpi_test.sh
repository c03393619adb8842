#!/bin/sh
# tests/mpi: navmc under mpirun (built with -DNAVMC_MPI=ON).
#   usage: mpi_test.sh MODE NAVMC MPIEXEC [REFERENCE_NAVMC]
#   MODE   run    -np 2 and -np 3 give a file identical to the single-process run
#          sweep  the same for a sweep (every point, the table and the CSV)
#          kill   killing rank 1 mid-run: non-zero exit, one error line, no output, no temporary file
#          interrupt  SIGINT to mpirun mid-run: non-zero exit, no output, no temporary file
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
kill | interrupt)
  # kill: SIGKILL to rank 1 (Open MPI then stops the job: SIGTERM, SIGKILL);
  # interrupt: SIGINT to mpirun (Ctrl-C), which stops the job the same way.
  mkdir "$WORK/out"
  OUT="$WORK/out/long.h5"
  timeout 120 $MPIRUN -np 2 "$NAVMC" run "$HERE/long.yaml" -o "$OUT" --threads 1 >"$WORK/stdout" 2>"$WORK/stderr" &
  JOB=$!
  # Wait until rank 0 has its temporary file and has written trials into it.
  i=0
  while :; do
    tmp="$(ls "$WORK/out" | grep '^long\.h5\.tmp\.' || true)"
    [ -n "$tmp" ] && [ "$(stat -c %s "$WORK/out/$tmp")" -gt 100000 ] && break
    i=$((i + 1))
    [ $i -lt 600 ] || { kill "$JOB" 2>/dev/null; fail "no trials written after 60 s"; }
    sleep 0.1
  done
  # The ranks of this job: their environment names the rank, their command line our directory.
  rank_pid() {
    for d in /proc/[0-9]*; do
      grep -qa "$WORK" "$d/cmdline" 2>/dev/null || continue
      tr '\0' '\n' <"$d/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$1" || continue
      echo "${d#/proc/}"
    done
  }
  victim="$(rank_pid 1)"
  [ -n "$victim" ] || { kill "$JOB" 2>/dev/null; fail "rank 1 not found"; }
  if [ "$MODE" = kill ]; then
    kill -KILL "$victim"
  else
    mpirun_pid="$(ps -o pid= --ppid "$JOB" | tr -d ' ')"  # timeout's child
    [ -n "$mpirun_pid" ] || fail "mpirun not found"
    kill -INT "$mpirun_pid"
  fi
  rc=0
  wait "$JOB" || rc=$?
  cat "$WORK/stderr" >&2
  [ "$rc" -ne 124 ] || fail "the job hung after the $MODE"
  [ "$rc" -ne 0 ] || fail "exit status 0 after the $MODE"
  sleep 1  # rank 0 may outlive mpirun for a moment
  [ -z "$(rank_pid 0)" ] || fail "rank 0 still running"
  [ ! -e "$OUT" ] || fail "an output file was written"
  left="$(ls -A "$WORK/out")"
  [ -z "$left" ] || fail "left behind: $left"
  if [ "$MODE" = kill ]; then
    # mpirun still relays rank 0's output here (after a Ctrl-C it may already be gone).
    [ "$(grep -c '^navmc: error: ' "$WORK/stderr")" -eq 1 ] || fail "expected one navmc error line"
    grep -q '^navmc: error: MPI job stopped' "$WORK/stderr" || fail "rank 0 did not report the stop"
  fi
  echo "$MODE (rank 1 pid $victim): exit $rc, no output, no temporary file"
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
