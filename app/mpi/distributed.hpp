// MPI (issue 11): `mpirun -np K navmc run|sweep ...` spreads the trials over K
// ranks, each running its trials with OpenMP, with results bitwise identical
// to one process. Compiled only with -DNAVMC_MPI=ON; no MPI header here, so the
// hooks in app/main.cpp and app/runner.cpp stay plain C++.
//
// Roles. Rank 0 runs the command as a single process would (loading, checks,
// files, summary, sweep points, signals); only run_monte_carlo is spread. The
// other ranks run no command: they serve the runs rank 0 sends them (one job
// per run_monte_carlo call: the resolved scenario, the trial range, threads).
//
// Work. Trials go out in blocks, on request, in increasing trial order, to
// whichever rank asks first (rank 0 computes blocks too); a block is 4 trials
// per thread of the rank that asks. Finished records travel back as flat bytes
// (record_codec.hpp); rank 0 buffers those that arrive early and adds them to
// the statistics strictly in trial order (and hands them to on_trial in that
// order), so the bits do not depend on the ranks, the threads or who ran which
// trial. Blocks are handed out only within a window of trials after the first
// unfinished one, which bounds rank 0's buffer.
//
// Failures. Every MPI call returns its error (MPI_ERRORS_RETURN) and is checked.
// A rank that fails a trial or cannot load the scenario sends the error to rank
// 0, which ends the run with that one line (exit 3, no output file) and aborts
// the job. A rank that dies makes Open MPI tear the job down: rank 0 receives
// SIGTERM (SIGKILL follows about a second later); its signal handler removes
// the temporary files at once, and rank 0 discards the run, prints one line
// and exits. Because a dead rank
// and an interrupt (Ctrl-C on mpirun, scancel) reach rank 0 the same way, an
// interrupted MPI run writes nothing (a sweep keeps its finished points in
// OUT.h5.partial for --resume).
#pragma once

#include <string>

#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "sim/trajectory/truth.hpp"

namespace navmc::app::mpi {

/// The process with MPI: initializes it, runs command_main on rank 0 and serves
/// trials on the others, then ends the job (rank 0's status is every rank's).
int run_process(int argc, char** argv, int (*command_main)(int, char**));

/// True on rank 0 of a job with more than one rank: run_monte_carlo then spreads
/// the trials over the ranks.
[[nodiscard]] bool distributed();

/// True when `message` is the job-stopped error and rank 0's signal handler
/// has already printed it (error_line then prints no second line).
[[nodiscard]] bool stop_already_reported(const std::string& message);

/// run_monte_carlo over every rank (called on rank 0 by run_monte_carlo).
/// @throws std::runtime_error when a rank fails or the job is stopped.
RunResult run_monte_carlo_distributed(const Scenario& s, const sim::Truth& truth, const RunOptions& opt);

}  // namespace navmc::app::mpi
