#!/bin/sh
# A navmc sweep as a Slurm batch job: one MPI rank per node, OpenMP on its
# cores; a covariance sweep (or one with more points than nodes) sends whole
# points to the ranks.
#   sbatch docs/slurm/navmc-sweep.sbatch SCENARIO OUT.h5 [navmc sweep options]
# At the time limit Slurm sends SIGTERM to every rank (SIGKILL follows
# KillWait later, 30 s by default): rank 0 keeps the finished points in
# OUT.h5.partial within a second. Submit the same job again: --resume
# continues from them (on any number of nodes) and, once the sweep is
# complete, only re-tabulates it.
# Locally, the same command under mpirun (tests/mpi/mpi_test.sh sweep_resume):
#   MPIRUN="mpirun -np 2" SLURM_CPUS_PER_TASK=1 sh docs/slurm/navmc-sweep.sbatch SCENARIO OUT.h5
#SBATCH --job-name=navmc-sweep
#SBATCH --nodes=8
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=04:00:00
set -eu
[ $# -ge 2 ] || { echo "usage: sbatch $0 SCENARIO OUT.h5 [navmc sweep options]" >&2; exit 2; }
SCENARIO="$1"
OUT="$2"
shift 2
# When mpirun itself is signalled (Ctrl-C, scancel of the batch step only),
# Open MPI waits this long before SIGTERM to the ranks and again before
# SIGKILL (default 1 s; rank 0 needs about 0.2 s to write what is finished).
export OMPI_MCA_odls_base_sigkill_timeout="${OMPI_MCA_odls_base_sigkill_timeout:-10}"
# A rank silent for 2 min (a frozen node) is declared lost: exit 3, the
# finished points kept; resubmit to complete them.
exec ${MPIRUN:-mpirun --bind-to none} ${NAVMC:-navmc} sweep "$SCENARIO" -o "$OUT" \
  --threads "${SLURM_CPUS_PER_TASK:-0}" --rank-timeout "2 min" --resume "$@"
