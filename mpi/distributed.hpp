// MPI (issue 11): `mpirun -np K navmc run|sweep ...` spreads the trials over K
// ranks, each running its trials with OpenMP, with results bitwise identical
// to one process. The engine's Scheduler for a job of several ranks: this
// layer calls the engine (engine/ensemble.hpp: run_block, OrderedReduction),
// the engine never includes it. Compiled only with -DNAVMC_MPI=ON; no MPI
// header here, so app/main.cpp's hook stays plain C++.
//
// Roles. Rank 0 runs the command as a single process would (loading, checks,
// files, summary, sweep points, signals); only the ensemble's trials are spread
// (scheduler(), injected into engine::RunOptions). The
// other ranks run no command: they serve the runs rank 0 sends them (one job
// per run of the ensemble: the resolved scenario, the trial range, threads).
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

#include <atomic>
#include <string>

#include "engine/ensemble.hpp"
#include "engine/scenario.hpp"

namespace navmc::mpi {

/// What the process needs from the command line, which this layer does not include.
struct ProcessHooks {
  int (*command_main)(int, char**) = nullptr;  // rank 0's command line
  std::atomic<bool>* stop = nullptr;           // the flag SIGINT / SIGTERM set
  void (*install_signal_handlers)() = nullptr; // the command line's handlers (worker ranks)
  /// The scenario of a resolved YAML text (the loader of the command line).
  engine::Scenario (*load_scenario)(const std::string& yaml, const std::string& source_file) = nullptr;
  int exit_ok = 0, exit_runtime = 3, exit_interrupted = 130;
};

/// The process with MPI: initializes it, runs command_main on rank 0 and serves
/// trials on the others, then ends the job (rank 0's status is every rank's).
int run_process(int argc, char** argv, const ProcessHooks& hooks);

/// The scheduler that spreads a run's trials over the ranks: on rank 0 of a
/// job with more than one rank; nullptr otherwise (the run stays local).
/// Its run() throws std::runtime_error when a rank fails or the job is stopped.
[[nodiscard]] const engine::Scheduler* scheduler();

/// True when `message` is the job-stopped error and rank 0's signal handler
/// has already printed it (error_line then prints no second line).
[[nodiscard]] bool stop_already_reported(const std::string& message);

}  // namespace navmc::mpi
